#include "dem/laws/registry.h"

#include "dem/error.h"
#include "dem/parameters.h"

namespace cemdem {

// Each law's file defines its factory. Registering a law is its declaration
// here and its entry in all_pair_laws() or all_bond_laws(): explicit, because
// a static initialiser in a file of a static library is dropped by the
// linker when nothing else refers to that file. The first entry of each list
// is the default of its selection.
std::unique_ptr<PairLawType> make_hertz_mindlin_law_type();
std::unique_ptr<PairLawType> make_linear_spring_dashpot_law_type();
std::unique_ptr<BondLawType> make_parallel_bond_law_type();

std::vector<std::unique_ptr<PairLawType>> all_pair_laws() {
  std::vector<std::unique_ptr<PairLawType>> l;
  l.push_back(make_hertz_mindlin_law_type());
  l.push_back(make_linear_spring_dashpot_law_type());
  return l;
}

std::vector<std::unique_ptr<BondLawType>> all_bond_laws() {
  std::vector<std::unique_ptr<BondLawType>> l;
  l.push_back(make_parallel_bond_law_type());
  return l;
}

namespace {

constexpr const char* kPairSection = "Contact";
constexpr const char* kBondSection = "Bonds";

template <typename T>
std::unique_ptr<T> find_by_name(std::vector<std::unique_ptr<T>> all, std::string_view name) {
  for (auto& t : all)
    if (t->info().name == name)
      return std::move(t);
  return nullptr;
}

// "a|b|c" for the selection's pattern, or "'a', 'b', 'c'" for a message.
template <typename T>
std::string names(const std::vector<std::unique_ptr<T>>& all, bool quoted) {
  std::string s;
  for (const auto& t : all) {
    if (!s.empty())
      s += quoted ? ", " : "|";
    // (Appended piecewise: GCC 12 warns -Wrestrict on "'" + name.)
    if (quoted)
      s += '\'';
    s += t->info().name;
    if (quoted)
      s += '\'';
  }
  return s;
}

// The selection's documentation: each choice with its summary.
template <typename T>
std::string selection_doc(const std::string& what, const std::vector<std::unique_ptr<T>>& all) {
  std::string s = what + ", by name (default '" + all.front()->info().name + "'):";
  for (const auto& t : all)
    s += " '" + t->info().name + "': " + t->info().summary + ";";
  s.back() = '.';
  return s;
}

template <typename T>
std::shared_ptr<T> parse_selection(ParameterSet& prm, std::vector<std::unique_ptr<T>> all,
                                   const char* kind) {
  const std::string name = prm.get("law");
  const std::string known = names(all, true);
  auto law = find_by_name(std::move(all), name);
  if (!law)
    prm.fail("law", std::string("no ") + kind + " of that name; the " + kind + "s are " + known);
  law->parse(prm);
  return law;
}

} // namespace

std::unique_ptr<PairLawType> make_pair_law_type(std::string_view name) {
  return find_by_name(all_pair_laws(), name);
}

std::unique_ptr<BondLawType> make_bond_law_type(std::string_view name) {
  return find_by_name(all_bond_laws(), name);
}

LawChoice::LawChoice()
    : pair_(std::move(all_pair_laws().front())), bond_(std::move(all_bond_laws().front())) {}

LawChoice::LawChoice(std::shared_ptr<const PairLawType> pair,
                     std::shared_ptr<const BondLawType> bond, std::string source)
    : pair_(std::move(pair)), bond_(std::move(bond)), source_(std::move(source)) {
  if (!pair_ || !bond_)
    throw Error("LawChoice: a pair law and a bond law are needed");
}

void declare_law_parameters(ParameterSet& prm) {
  {
    Subsection s(prm, kPairSection);
    const auto laws = all_pair_laws();
    prm.declare_selection("law", laws.front()->info().name, names(laws, false),
                          selection_doc("The contact law", laws) +
                              " Walls, rings and the FE sleeve meet the grains with the same "
                              "law, with the wall material against the grain's.");
    for (const auto& l : laws)
      l->declare(prm);
  }
  Subsection s(prm, kBondSection);
  const auto laws = all_bond_laws();
  prm.declare_selection("law", laws.front()->info().name, names(laws, false),
                        selection_doc("The cement bond law of bonded pairs", laws));
  for (const auto& l : laws)
    l->declare(prm);
}

LawChoice parse_laws(ParameterSet& prm) {
  std::shared_ptr<PairLawType> pair;
  {
    Subsection s(prm, kPairSection);
    pair = parse_selection(prm, all_pair_laws(), "pair law");
  }
  std::shared_ptr<BondLawType> bond;
  {
    Subsection s(prm, kBondSection);
    bond = parse_selection(prm, all_bond_laws(), "bond law");
  }
  return LawChoice(std::move(pair), std::move(bond), prm.source());
}

std::unique_ptr<PairInteraction> make_pair_law(const LawChoice& laws, bool bonds,
                                               std::shared_ptr<const ActiveEffects> effects,
                                               bool boundaries) {
  const PairLawRequest request{bonds, &laws.bond(), std::move(effects)};
  try {
    auto law = laws.pair().make(request);
    if (boundaries && !law->boundary_law())
      throw Error("has no boundary form, so it cannot act on walls, rings or the FE sleeve; "
                  "use a law with one for a case with boundaries");
    return law;
  } catch (const Error& e) {
    // In the form of ParameterSet::fail(): the user fixes it at that line.
    const std::string file = laws.source().empty() ? std::string() : laws.source() + ": ";
    throw Error(file + "parameter '" + kPairSection + "/law' = '" + laws.pair().info().name +
                "': " + e.what());
  }
}

std::unique_ptr<PairInteraction> make_pair_law(bool bonds,
                                               std::shared_ptr<const ActiveEffects> effects) {
  return make_pair_law(LawChoice(), bonds, std::move(effects));
}

} // namespace cemdem
