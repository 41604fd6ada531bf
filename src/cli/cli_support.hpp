// What every subcommand shares: reading FILE arguments, the outputs as one
// transaction, the certification report and its exit code, number options.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"
#include "systole/io/output_files.hpp"

namespace systole::cli {

/// Protects a FILE argument (a path; builtin:KIND[:k=v,...] names no file)
/// from being overwritten by the command's outputs.
void protect_input(io::OutputFiles& outputs, const std::string& spec);

/// A finite number >= 0 ("inf" allowed when `allow_inf`), or UsageError
/// naming the option.
double parse_nonnegative(const std::string& text, const std::string& option, bool allow_inf);

/// A count >= 0 (digits only), or UsageError naming the option.
std::size_t parse_count(const std::string& text, const std::string& option);

/// Decisions of a run that are not certified: comparisons the exact filter
/// could not settle (taken as ties) and ties declared by the probabilistic
/// modular test. Read from the engine's statistics and the exact layer's
/// decision counters.
struct Certification {
  std::uint64_t undecided = 0, probabilistic = 0;
  bool fast_mode = false;
  bool certified() const { return !fast_mode && undecided == 0 && probabilistic == 0; }
  /// One line for the text output ("certified: every decision exact" or what
  /// was not, and what it means for the answer).
  std::string text() const;
  nlohmann::ordered_json json() const;
};

/// Prints the warning for an uncertified run on stderr; with
/// --require-certified, such a run is exit 4 (after its outputs are written,
/// so nothing computed is lost). Returns the exit code.
int finish(const Certification& c, bool require_certified);

/// Where a path point lies in space (embedded surfaces), in doubles.
std::array<double, 3> position_of(const geometry::Surface& s, const geodesic::PathPoint& q);

/// "0.12 s", "3.4 ms", "98 µs": a duration as people read it.
std::string seconds_text(double seconds);

}  // namespace systole::cli
