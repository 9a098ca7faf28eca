#pragma once
// Which reference rows calibrate a diagnosis and which are held out.
//
// A selection is terms separated by ',', all of which must hold; a term is
// KEY=VALUE or KEY!=VALUE, VALUE may list alternatives with '|'. Keys: test,
// cement_content, confining_pressure (Pa; matches a row that has it),
// history, observable, regime. Examples:
//   cement_content=0.025            the 2.5 % rows
//   observable!=vs_end_over_initial,test=triaxial|shear vs
// The empty selection selects every row.

#include "gap/reference.h"

#include <string>
#include <vector>

namespace cemdem::gap {

class Selection {
public:
  Selection() = default;
  // Throws Error naming `option` on an unknown key or a malformed term.
  Selection(const std::string& text, const std::string& option);

  bool matches(const ReferenceRow& row) const;
  bool empty() const { return terms_.empty(); }
  const std::string& text() const { return text_; }

private:
  struct Term {
    std::string key;
    bool negate = false;
    std::vector<std::string> values;
  };
  std::vector<Term> terms_;
  std::string text_;
};

// The regime of an observable (gap/observables.h), ratios by their base.
std::string regime_of(const std::string& observable);

} // namespace cemdem::gap
