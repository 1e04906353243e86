#include <array>
#include <fstream>
#include <string>

#include "geodata/geodata.hpp"

namespace plans::geodata {
namespace {

enum class Format { wmm_cof, igrf_table };

struct KnownModel {
  std::string_view name;
  std::string_view file;
  Format format;
};

constexpr std::array known_models{
    KnownModel{"wmm2025", "geomag/WMM2025.COF", Format::wmm_cof},
    KnownModel{"wmm2020", "geomag/WMM2020.COF", Format::wmm_cof},
    KnownModel{"igrf14", "geomag/igrf14coeffs.txt", Format::igrf_table},
};

}  // namespace

std::vector<std::string_view> magnetic_model_names() {
  std::vector<std::string_view> names;
  for (const auto& m : known_models) names.push_back(m.name);
  return names;
}

geomag::MagneticModel load_magnetic_model(std::string_view name) {
  for (const auto& m : known_models) {
    if (m.name != name) continue;
    const auto path = data_file(m.file);
    std::ifstream in(path);
    if (!in) throw DataError("cannot open magnetic model file " + path.string());
    return m.format == Format::wmm_cof ? geomag::MagneticModel::from_wmm_cof(in, path.string())
                                       : geomag::MagneticModel::from_igrf_table(in, path.string());
  }
  std::string known;
  for (const auto& m : known_models) known += (known.empty() ? "" : ", ") + std::string(m.name);
  throw DataError("unknown magnetic model '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace plans::geodata
