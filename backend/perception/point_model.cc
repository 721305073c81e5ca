#include "perception/point_model.h"

#include <stdexcept>

namespace tandem::perception {

const char* SymmetryName(ModelSymmetry symmetry) {
  return symmetry == ModelSymmetry::kRotationalZ ? "rotational_z" : "none";
}

void PointModel::Validate() const {
  const std::string what = "point model '" + name + "': ";
  if (points_O.empty()) throw std::invalid_argument(what + "points_O is empty");
  if (normals_O.size() != points_O.size())
    throw std::invalid_argument(what + "normals_O has " + std::to_string(normals_O.size()) +
                                " entries, points_O " + std::to_string(points_O.size()));
  if (!(point_spacing_m > 0))
    throw std::invalid_argument(what + "point_spacing_m = " + std::to_string(point_spacing_m) +
                                " must be > 0");
  if (bounds_O.isEmpty()) throw std::invalid_argument(what + "bounds_O is empty");
}

}  // namespace tandem::perception
