#pragma once
// Scenario files (TOML, read with toml++). One general mechanism: a schema lists every key with
// its type, unit, default and meaning (study/scenario_schema.cpp); a file is checked against it
// strictly — an unknown key, a wrong type or a value out of range is an InputError naming the
// file, the line and the key — and every key not given takes its documented default.
// `stray run --print-defaults` prints the schema as a commented TOML reference.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace stray::study {

enum class KeyKind {
  number,       // a float (integers accepted)
  integer,      // a whole number
  string,       // text; `choices` restricts it
  boolean,
  number_list,  // [1.0, 2.0]
  string_list,  // ["a", "b"]
  free_table,   // a sub-table of KEY = number|string, checked by the module that reads it
};

struct KeySpec {
  std::string path;          // "pst.angles_deg"
  KeyKind kind;
  std::string default_toml;  // the default as TOML text ("0.5", "\"vaned\"", "[0.0]"); "" = no default
  std::string unit;          // "deg", "mm", "W/m^2", "" for none
  std::string help;
  double min = -1e308, max = 1e308;  // inclusive bounds for numbers and integers (each list element)
  std::vector<std::string> choices;  // allowed strings
};

const std::vector<KeySpec>& scenario_schema();

using ScenarioValue = std::variant<double, long long, std::string, bool, std::vector<double>,
                                   std::vector<std::string>, std::map<std::string, std::string>>;

class Scenario {
 public:
  // Every key at its default.
  static Scenario defaults();
  // Parse and check a file; throws InputError "FILE:LINE: key 'a.b': reason".
  static Scenario load(const std::filesystem::path& file);
  // A command's scenario: `file` (empty: the built-in default) with each `--set KEY=VALUE` over
  // it (InputError naming --set when a setting has no '=').
  static Scenario from_command_line(const std::string& file, const std::vector<std::string>& sets);
  // Parse and check TOML text as if it were the content of `file` (paths resolve against its folder).
  static Scenario parse(const std::string& toml_text, const std::filesystem::path& file);

  double number(const std::string& key) const;
  long long integer(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::vector<double>& numbers(const std::string& key) const;
  const std::vector<std::string>& strings(const std::string& key) const;
  const std::map<std::string, std::string>& table(const std::string& key) const;
  bool has(const std::string& key) const;      // set (by the file or a default)
  bool given(const std::string& key) const;    // set by the file itself
  // A path value resolved against the scenario file's folder.
  std::filesystem::path path(const std::string& key) const;
  // "FILE:LINE" where the key was given, or "default" — for errors found after loading.
  std::string origin(const std::string& key) const;
  // Override one key from the command line (`--set pst.rays=1e6`), checked like the file.
  void set(const std::string& key, const std::string& toml_value);

  const std::filesystem::path& file() const { return file_; }
  nlohmann::json to_json() const;  // every key and value, for summary.json
  // The keys given (by the file or set) as a TOML document that loads back to the same scenario
  // from any folder: file paths (baffle.mesh, optics.lens_file, earth.grid_file and the table:
  // files of the scatter models) written absolute.
  std::string to_toml() const;

 private:
  std::filesystem::path file_;
  std::map<std::string, ScenarioValue> values_;
  std::map<std::string, std::string> origins_;
  const ScenarioValue& value(const std::string& key) const;
};

// The terms of a scatter model string (optics.lens_scatter, optics.surface_scatter): "a+b" gives
// {"a", "b"}, "none" none.
std::vector<std::string> scatter_model_terms(const std::string& model);

// A free table (baffle.set, detector.pmt) as a TOML inline table: numbers bare, other values
// quoted: {length_mm = 262.5, vanes = "auto"}.
std::string toml_inline_table(const std::map<std::string, std::string>& table);

// The schema as a commented TOML document: every key with its unit, default and meaning. Keys
// that apply to optics.model = "lens" only are printed commented out, so that the document is
// itself a scenario `stray run` accepts.
std::string scenario_reference();

// The [optics] keys that apply to model = "lens" only (giving one with the ideal lens exits 2).
const std::vector<std::string>& lens_model_keys();

}  // namespace stray::study
