#pragma once
// Typed, checked access to tinygltf::Value trees (the JSON of `extras` objects): each accessor
// names the element it reads in its InputError.

#include <string>

#include <tiny_gltf.h>

namespace semnav::sim::internal {

/// The member `key` of `object`, or nullptr when `object` is not an object or lacks the key.
/// Never throws.
const tinygltf::Value* Member(const tinygltf::Value& object, const std::string& key);

/// The finite number `v`. Throws InputError "<where>: expected a number" or "<where>: not
/// finite".
double Number(const tinygltf::Value& v, const std::string& where);

/// The string `v`. Throws InputError "<where>: expected a string".
std::string String(const tinygltf::Value& v, const std::string& where);

/// The boolean `v`. Throws InputError "<where>: expected true or false".
bool Bool(const tinygltf::Value& v, const std::string& where);

}  // namespace semnav::sim::internal
