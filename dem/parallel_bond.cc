#include "dem/parallel_bond.h"

namespace cemdem {

const char* to_string(BondState s) {
  switch (s) {
  case BondState::intact:
    return "intact";
  case BondState::broken_normal:
    return "normal";
  case BondState::broken_shear:
    return "shear";
  }
  return "?";
}

} // namespace cemdem
