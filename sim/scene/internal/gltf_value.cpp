#include "sim/scene/internal/gltf_value.h"

#include <cmath>

#include "nav/core/errors.h"

namespace semnav::sim::internal {

const tinygltf::Value* Member(const tinygltf::Value& object, const std::string& key) {
  if (!object.IsObject() || !object.Has(key)) return nullptr;
  return &object.Get(key);
}

double Number(const tinygltf::Value& v, const std::string& where) {
  if (!v.IsNumber()) throw InputError(where + ": expected a number");
  const double d = v.GetNumberAsDouble();
  if (!std::isfinite(d)) throw InputError(where + ": not finite");
  return d;
}

std::string String(const tinygltf::Value& v, const std::string& where) {
  if (!v.IsString()) throw InputError(where + ": expected a string");
  return v.Get<std::string>();
}

bool Bool(const tinygltf::Value& v, const std::string& where) {
  if (!v.IsBool()) throw InputError(where + ": expected true or false");
  return v.Get<bool>();
}

}  // namespace semnav::sim::internal
