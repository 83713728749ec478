#pragma once
// How scene files, the command line, stats and image metadata spell the
// enumerated settings of engine/settings.h: one table per enum, read by the
// scene loader (its choices), the CLI (the values its flags accept) and
// whatever prints a setting, so that none of them keeps a list of its own.
// Renderers take the enums themselves and compare no strings.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "engine/settings.h"

namespace penumbra {

template <class Enum>
struct SettingName {
  Enum value;
  std::string_view name;
};

/// Specialised for each enumerated setting: `table` holds every value once,
/// in the order messages and --help list them.
template <class Enum>
struct SettingNames;

template <>
struct SettingNames<FilterKind> {
  static constexpr std::array<SettingName<FilterKind>, 4> table{{{FilterKind::Box, "box"},
                                                                 {FilterKind::Tent, "tent"},
                                                                 {FilterKind::Gaussian, "gaussian"},
                                                                 {FilterKind::Mitchell, "mitchell"}}};
};

template <>
struct SettingNames<ToneMap> {
  static constexpr std::array<SettingName<ToneMap>, 3> table{
      {{ToneMap::Clamp, "clamp"}, {ToneMap::Reinhard, "reinhard"}, {ToneMap::Aces, "aces"}}};
};

template <>
struct SettingNames<FresnelMode> {
  static constexpr std::array<SettingName<FresnelMode>, 2> table{
      {{FresnelMode::Exact, "exact"}, {FresnelMode::Schlick, "schlick"}}};
};

template <>
struct SettingNames<FormFactorKind> {
  static constexpr std::array<SettingName<FormFactorKind>, 3> table{{{FormFactorKind::Hemicube, "hemicube"},
                                                                     {FormFactorKind::Raycast, "raycast"},
                                                                     {FormFactorKind::Analytic, "analytic"}}};
};

template <>
struct SettingNames<SolverKind> {
  static constexpr std::array<SettingName<SolverKind>, 4> table{{{SolverKind::Jacobi, "jacobi"},
                                                                 {SolverKind::GaussSeidel, "gauss-seidel"},
                                                                 {SolverKind::Southwell, "southwell"},
                                                                 {SolverKind::Hierarchical, "hierarchical"}}};
};

template <>
struct SettingNames<SamplerKind> {
  static constexpr std::array<SettingName<SamplerKind>, 3> table{{{SamplerKind::Independent, "independent"},
                                                                  {SamplerKind::Stratified, "stratified"},
                                                                  {SamplerKind::Sobol, "sobol"}}};
};

/// The value's name; empty for a value outside its table (a cast from a number).
template <class Enum>
constexpr std::string_view settingName(Enum value) {
  for (const SettingName<Enum>& entry : SettingNames<Enum>::table)
    if (entry.value == value) return entry.name;
  return {};
}

/// The value called `name`; nullopt for any other name (the check is exact: "ACES" is not "aces").
template <class Enum>
constexpr std::optional<Enum> parseSetting(std::string_view name) {
  for (const SettingName<Enum>& entry : SettingNames<Enum>::table)
    if (entry.name == name) return entry.value;
  return std::nullopt;
}

/// Every name, in the table's order.
template <class Enum>
constexpr std::array<std::string_view, SettingNames<Enum>::table.size()> settingNames() {
  std::array<std::string_view, SettingNames<Enum>::table.size()> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = SettingNames<Enum>::table[i].name;
  return names;
}

/// The names for a message: "clamp, reinhard, aces", or with lastSeparator
/// " or ", "clamp, reinhard or aces".
template <class Enum>
std::string settingNameList(std::string_view lastSeparator = ", ") {
  std::string out;
  const auto names = settingNames<Enum>();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? lastSeparator : std::string_view(", ");
    out += names[i];
  }
  return out;
}

}  // namespace penumbra
