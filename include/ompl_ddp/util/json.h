// How the project's value types become JSON (nlohmann): each type lists its fields once,
//
//   OMPL_DDP_JSON_FIELDS(ExecutorOptions, track_states, replan, speed_mps, ...)
//
// in the namespace of the type, which defines to_json and from_json for it (or
// OMPL_DDP_JSON_REQUIRED_FIELDS, whose from_json refuses a missing key). Each field is
// written under its own name. NaN and infinities are written as null (JSON has neither) and
// null is read back as NaN; an unset std::optional is null. Reading leaves a field whose key
// is missing as it was, so from_json(j, value) fills in what an older file lacks from `value`'s
// defaults. Also here: Eigen's fixed-size vectors as arrays, quaternions as [x, y, z, w]
// (OMPL's order).
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace nlohmann {

template <typename T>
struct adl_serializer<std::optional<T>> {
  static void to_json(json& j, const std::optional<T>& v) {
    if (v) {
      j = *v;
    } else {
      j = nullptr;
    }
  }
  static void from_json(const json& j, std::optional<T>& v) {
    if (j.is_null()) {
      v.reset();
    } else {
      v = j.get<T>();
    }
  }
};

template <typename S, int R, int O, int MR, int MC>
struct adl_serializer<Eigen::Matrix<S, R, 1, O, MR, MC>> {
  static_assert(R > 0, "fixed-size vectors only");
  using Vector = Eigen::Matrix<S, R, 1, O, MR, MC>;
  static void to_json(json& j, const Vector& v) {
    j = json::array();
    for (int i = 0; i < R; ++i) j.push_back(v[i]);
  }
  static void from_json(const json& j, Vector& v) {
    if (!j.is_array() || j.size() != static_cast<std::size_t>(R)) {
      throw std::invalid_argument("expected " + std::to_string(R) + " numbers, got " + j.dump());
    }
    for (int i = 0; i < R; ++i) v[i] = j.at(static_cast<std::size_t>(i)).get<S>();
  }
};

template <>
struct adl_serializer<Eigen::Quaterniond> {
  static void to_json(json& j, const Eigen::Quaterniond& q) { j = json::array({q.x(), q.y(), q.z(), q.w()}); }
  static void from_json(const json& j, Eigen::Quaterniond& q) {
    if (!j.is_array() || j.size() != 4) throw std::invalid_argument("expected a quaternion [x, y, z, w], got " + j.dump());
    q = Eigen::Quaterniond(j.at(3).get<double>(), j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
  }
};

}  // namespace nlohmann

namespace ompl_ddp::util::json_detail {

template <typename T>
void putField(nlohmann::json& j, const char* key, const T& value) {
  j[key] = value;
}

template <typename T>
void getField(const nlohmann::json& j, const char* key, T& value) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  if constexpr (std::is_floating_point_v<T>) {
    value = it->is_null() ? std::numeric_limits<T>::quiet_NaN() : it->template get<T>();
  } else {
    it->get_to(value);
  }
}

template <typename T>
void getRequiredField(const nlohmann::json& j, const char* key, T& value) {
  if (!j.is_object() || !j.contains(key)) throw std::invalid_argument(std::string("missing key \"") + key + "\"");
  getField(j, key, value);
}

}  // namespace ompl_ddp::util::json_detail

#define OMPL_DDP_JSON_PUT_FIELD(field) ::ompl_ddp::util::json_detail::putField(json_, #field, value_.field);
#define OMPL_DDP_JSON_GET_FIELD(field) ::ompl_ddp::util::json_detail::getField(json_, #field, value_.field);
#define OMPL_DDP_JSON_GET_REQUIRED_FIELD(field) ::ompl_ddp::util::json_detail::getRequiredField(json_, #field, value_.field);

// One reader for both kinds of field list: GET is the macro that reads one field.
#define OMPL_DDP_JSON_FIELDS_WITH(GET, Type, ...)                                             \
  inline void to_json(nlohmann::json& json_, const Type& value_) {                            \
    json_ = nlohmann::json::object();                                                         \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(OMPL_DDP_JSON_PUT_FIELD, __VA_ARGS__))           \
  }                                                                                           \
  inline void from_json(const nlohmann::json& json_, Type& value_) {                          \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(GET, __VA_ARGS__))                               \
  }

/// to_json and from_json of Type through its fields (see the top of this file).
#define OMPL_DDP_JSON_FIELDS(Type, ...) OMPL_DDP_JSON_FIELDS_WITH(OMPL_DDP_JSON_GET_FIELD, Type, __VA_ARGS__)

/// As OMPL_DDP_JSON_FIELDS, but reading throws std::invalid_argument("missing key \"<field>\"")
/// for a key that is not there.
#define OMPL_DDP_JSON_REQUIRED_FIELDS(Type, ...) OMPL_DDP_JSON_FIELDS_WITH(OMPL_DDP_JSON_GET_REQUIRED_FIELD, Type, __VA_ARGS__)
