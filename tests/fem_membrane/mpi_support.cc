// The one TU of the membrane tests that includes deal.II's MPI header.
#include "support.h"

#include <deal.II/base/mpi.h>

namespace cemdem::membrane::testing {

void ensure_mpi() {
  static int argc = 1;
  static char name[] = "test_fem_membrane";
  static char* argv_storage[] = {name, nullptr};
  static char** argv = argv_storage;
  static dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
}

} // namespace cemdem::membrane::testing
