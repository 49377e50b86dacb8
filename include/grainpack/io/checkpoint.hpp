// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <typeindex>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/dem/material.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/detail/fnv1a.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/sphere.hpp"

// Checkpoints: the complete state of a World (particles, contact history, walls, periodic domain,
// time, step, counters) plus any protocol state and random generators, so that a restarted run
// continues bit for bit.
//
// File format (version 2), little-endian:
//   offset  0  8 bytes  magic "GPCHKPT\0"
//   offset  8  u32      format version (2; version 1, before grain tags and exact polyhedra, is
//                       refused with a message saying so)
//   offset 12  u32      0 (reserved)
//   offset 16  u64      payload length in bytes
//   offset 24  u64      FNV-1a 64-bit hash of the payload
//   offset 32  payload: the World's shape type names, WorldDef, materials, World::save_state,
//              then the extra objects in the order given.
// Values: integers as u32/u64, doubles as their IEEE-754 bits (u64), bool as one byte, vectors
// as a u64 count and the elements, strings as a u64 length and the bytes, an Rng as the text of
// its standard operator<< (the standard fixes mt19937_64's state text).
// Written to "<path>.tmp" in the same directory, then renamed over <path> (atomic on POSIX).

namespace grainpack {

class CheckpointWriter;
class CheckpointReader;

/// Customization point: how a shape type is stored in a checkpoint. Specialise for a host shape
/// with `static constexpr std::string_view name`, `static void write(CheckpointWriter&, const S&)`
/// and `static S read(CheckpointReader&)`; read must rebuild the value exactly (bit for bit) for
/// the restart to be exact. Alternatively restore_checkpoint keeps the World's own shapes.
template <class S>
struct ShapeCodec;

/// Writes checkpoint values into a byte buffer (the archive World::save_state calls).
class CheckpointWriter {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    buffer_.insert(buffer_.end(), p, p + size);
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) buffer_.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) buffer_.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }

  void operator()(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void operator()(bool v) { buffer_.push_back(v ? 1 : 0); }
  void operator()(std::uint32_t v) { u32(v); }
  void operator()(std::uint64_t v) { u64(v); }
  void operator()(const Vec3& v) {
    for (int i = 0; i < 3; ++i) (*this)(v[i]);
  }
  void operator()(const Eigen::Quaterniond& q) {
    (*this)(q.w()), (*this)(q.x()), (*this)(q.y()), (*this)(q.z());
  }
  void operator()(const std::string& s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  /// The generator's full state, as the text of its standard stream output.
  void operator()(const Rng& rng) {
    std::ostringstream text;
    text << rng;
    (*this)(text.str());
  }
  template <class T>
  void operator()(const std::vector<T>& values) {
    u64(values.size());
    for (const T& v : values) (*this)(v);
  }
  template <class T, class F>
  void sequence(const std::vector<T>& values, F&& visit_element) {
    u64(values.size());
    for (const T& v : values) visit_element(v);
  }
  template <class S>
  void shapes(const std::vector<S>& values) {
    u64(values.size());
    for (const S& s : values) ShapeCodec<S>::write(*this, s);
  }
  void check_sizes(std::size_t, std::initializer_list<std::size_t>) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("checkpoint writer: " + what);
  }

  const std::vector<unsigned char>& buffer() const { return buffer_; }

 private:
  std::vector<unsigned char> buffer_;
};

/// Reads checkpoint values from a payload; every inconsistency throws std::runtime_error naming
/// the file.
class CheckpointReader {
 public:
  CheckpointReader(const unsigned char* data, std::size_t size, std::string file)
      : data_(data), size_(size), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("checkpoint " + file_ + ": corrupt: " + what);
  }
  void bytes(void* out, std::size_t size) {
    if (size > size_ - position_) {
      fail("the payload ends inside a value (" + std::to_string(size) + " bytes at offset " +
           std::to_string(position_) + " of " + std::to_string(size_) + ")");
    }
    std::memcpy(out, data_ + position_, size);
    position_ += size;
  }
  std::uint64_t u64() {
    unsigned char b[8];
    bytes(b, 8);
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | b[i];
    return v;
  }
  std::uint32_t u32() {
    unsigned char b[4];
    bytes(b, 4);
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | b[i];
    return v;
  }
  /// A count of elements of at least `min_bytes` each, checked against what is left.
  std::size_t count(std::size_t min_bytes) {
    const std::uint64_t n = u64();
    if (n > (size_ - position_) / std::max<std::size_t>(min_bytes, 1)) {
      fail("a count of " + std::to_string(n) + " exceeds the " +
           std::to_string(size_ - position_) + " bytes left");
    }
    return static_cast<std::size_t>(n);
  }

  void operator()(double& v) { v = std::bit_cast<double>(u64()); }
  void operator()(bool& v) {
    unsigned char b = 0;
    bytes(&b, 1);
    if (b > 1) fail("a boolean byte is " + std::to_string(b));
    v = (b == 1);
  }
  void operator()(std::uint32_t& v) { v = u32(); }
  void operator()(std::uint64_t& v) { v = u64(); }
  void operator()(Vec3& v) {
    for (int i = 0; i < 3; ++i) (*this)(v[i]);
  }
  void operator()(Eigen::Quaterniond& q) {
    double w, x, y, z;
    (*this)(w), (*this)(x), (*this)(y), (*this)(z);
    q = Eigen::Quaterniond(w, x, y, z);
  }
  void operator()(std::string& s) {
    s.resize(count(1));
    bytes(s.data(), s.size());
  }
  void operator()(Rng& rng) {
    std::string state;
    (*this)(state);
    std::istringstream text(state);
    text >> rng;
    if (!text) fail("a random generator state does not parse");
  }
  // Vectors grow element by element as the bytes are read, not by the stored count up front: an
  // element takes up to 15 times its encoded size in memory (a PairState: 120 against 8), so a
  // count that passes count(1) could still ask for far more memory than the file justifies.
  template <class T>
  void operator()(std::vector<T>& values) {
    const std::size_t n = count(1);
    values.clear();
    for (std::size_t i = 0; i < n; ++i) (*this)(values.emplace_back());
  }
  template <class T, class F>
  void sequence(std::vector<T>& values, F&& visit_element) {
    const std::size_t n = count(1);
    values.clear();
    for (std::size_t i = 0; i < n; ++i) visit_element(values.emplace_back());
  }
  template <class S>
  void shapes(std::vector<S>& values) {
    const std::size_t n = count(1);
    values.clear();
    const auto reference = reference_.find(std::type_index(typeid(S)));
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t begin = position_;
      S shape = ShapeCodec<S>::read(*this);
      if (reference == reference_.end()) {
        values.push_back(std::move(shape));
        continue;
      }
      // restore_checkpoint: keep the World's own shape after checking it is the stored one.
      const auto& own = *static_cast<const std::vector<S>*>(reference->second);
      CheckpointWriter encoded;
      if (i < own.size()) ShapeCodec<S>::write(encoded, own[i]);
      const auto& e = encoded.buffer();
      if (i >= own.size() || e.size() != position_ - begin ||
          std::memcmp(e.data(), data_ + begin, e.size()) != 0) {
        throw std::runtime_error("checkpoint " + file_ + ": " + std::string(ShapeCodec<S>::name) +
                                 " " + std::to_string(i) +
                                 " differs from the World's shape it is restored into");
      }
      values.push_back(own[i]);
    }
  }
  void check_sizes(std::size_t n, std::initializer_list<std::size_t> sizes) {
    for (std::size_t s : sizes) {
      if (s != n) fail("particle arrays of different lengths (" + std::to_string(s) + " and " +
                       std::to_string(n) + ")");
    }
  }

  /// Shapes of type S are taken from `own` (restore_checkpoint) instead of being rebuilt.
  template <class S>
  void keep_shapes(const std::vector<S>& own) {
    reference_[std::type_index(typeid(S))] = &own;
  }
  /// Called by a ShapeCodec whose rebuilt value may differ in the last bits from the stored one.
  void note_inexact_shape() { ++inexact_shapes_; }
  std::size_t inexact_shapes() const { return inexact_shapes_; }
  bool at_end() const { return position_ == size_; }
  const std::string& file() const { return file_; }

 private:
  const unsigned char* data_;
  std::size_t size_;
  std::size_t position_ = 0;
  std::string file_;
  std::unordered_map<std::type_index, const void*> reference_;
  std::size_t inexact_shapes_ = 0;
};

template <>
struct ShapeCodec<Sphere> {
  static constexpr std::string_view name = "Sphere";
  static void write(CheckpointWriter& w, const Sphere& s) { w(s.radius()); }
  static Sphere read(CheckpointReader& r) {
    double radius;
    r(radius);
    if (!(radius > 0.0 && std::isfinite(radius))) r.fail("a sphere radius is not finite and > 0");
    return Sphere(radius);
  }
};

template <>
struct ShapeCodec<Ellipsoid> {
  static constexpr std::string_view name = "Ellipsoid";
  static void write(CheckpointWriter& w, const Ellipsoid& e) { w(e.semi_axes()); }
  static Ellipsoid read(CheckpointReader& r) {
    Vec3 axes;
    r(axes);
    try {
      return Ellipsoid(axes.x(), axes.y(), axes.z());
    } catch (const std::invalid_argument& error) {
      r.fail(std::string("an ellipsoid: ") + error.what());
    }
  }
};

/// Everything the polyhedron's construction rounded (ConvexPolyhedron::ExactData): body-frame
/// vertices, faces, face planes and mass properties, as stored bits, so that the polyhedron read
/// back is the written one bit for bit, in any process. Rebuilding from the vertices alone would
/// recentre them and recompute the planes, an ulp off for most polyhedra.
template <>
struct ShapeCodec<ConvexPolyhedron> {
  static constexpr std::string_view name = "ConvexPolyhedron";
  static void write(CheckpointWriter& w, const ConvexPolyhedron& p) {
    const ConvexPolyhedron::ExactData d = p.exact_data();
    w(d.vertices);
    w.u64(d.faces.size());
    for (const auto& face : d.faces) {
      w.u64(face.size());
      for (int i : face) w.u32(static_cast<std::uint32_t>(i));
    }
    w(d.face_normals), w(d.face_offsets), w(d.centroid_offset);
    for (int k = 0; k < 9; ++k) w(d.unit_density_inertia(k));
    w(d.volume), w(d.surface_area), w(d.bounding_radius);
  }
  static ConvexPolyhedron read(CheckpointReader& r) {
    ConvexPolyhedron::ExactData d;
    r(d.vertices);
    d.faces.resize(r.count(8));
    for (auto& face : d.faces) {
      face.resize(r.count(4));
      for (int& i : face) i = static_cast<int>(r.u32());
    }
    r(d.face_normals), r(d.face_offsets), r(d.centroid_offset);
    for (int k = 0; k < 9; ++k) r(d.unit_density_inertia(k));
    r(d.volume), r(d.surface_area), r(d.bounding_radius);
    try {
      return ConvexPolyhedron::from_exact_data(std::move(d));
    } catch (const std::invalid_argument& error) {
      r.fail(std::string("a polyhedron: ") + error.what());
    }
  }
};

namespace detail {

inline constexpr char checkpoint_magic[8] = {'G', 'P', 'C', 'H', 'K', 'P', 'T', '\0'};
inline constexpr std::uint32_t checkpoint_version = 2;
inline constexpr std::size_t checkpoint_header_size = 32;

template <class W>
struct WorldShapes;
template <Shape... Ws>
struct WorldShapes<World<Ws...>> {
  static std::vector<std::string> names() { return {std::string(ShapeCodec<Ws>::name)...}; }
};

inline std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// The WorldDef and materials, field by field (either archive).
template <class Def, class Materials, class Archive>
void visit_configuration(Def& def, Materials& materials, Archive& ar) {
  ar(def.gravity), ar(def.time_step);
  auto law = static_cast<std::uint32_t>(def.contact_law);
  ar(law);
  ar(def.linear_normal_stiffness), ar(def.linear_tangential_stiffness_ratio), ar(def.allow_tension);
  ar(def.local_damping), ar(def.domain.lower), ar(def.domain.upper);
  for (auto& p : def.domain.periodic) ar(p);
  ar(def.neighbor_skin), ar(def.max_overlap), ar(def.max_step_displacement);
  auto method = static_cast<std::uint32_t>(def.narrowphase.method);
  ar(method);
  ar(def.narrowphase.epa_tolerance), ar(def.narrowphase.mpr_tolerance);
  ar(def.narrowphase.dist_tolerance);
  std::uint32_t gjk = def.narrowphase.gjk_max_iterations, calls = def.narrowphase.max_support_calls;
  ar(gjk), ar(calls);
  if constexpr (!std::is_const_v<Def>) {
    if (law > 1) ar.fail("contact law " + std::to_string(law));
    if (method > 2) ar.fail("narrowphase method " + std::to_string(method));
    def.contact_law = static_cast<ContactLawKind>(law);
    def.narrowphase.method = static_cast<decltype(def.narrowphase.method)>(method);
    def.narrowphase.gjk_max_iterations = gjk;
    def.narrowphase.max_support_calls = calls;
  }
  ar.sequence(materials, [&](auto& m) {
    ar(m.density), ar(m.youngs_modulus), ar(m.poisson_ratio), ar(m.restitution), ar(m.friction);
    ar(m.rolling_friction);
  });
}

/// Protocol states and generators after the World: an Rng directly, anything else through its
/// static visit(self, archive).
template <class Archive, class T>
void visit_extra(Archive& ar, T& extra) {
  if constexpr (std::is_same_v<std::remove_const_t<T>, Rng>) {
    ar(extra);
  } else {
    std::remove_const_t<T>::visit(extra, ar);
  }
}

/// The payload of a checkpoint file's bytes, after checking the header (magic, version, length,
/// checksum); std::runtime_error naming `file` otherwise.
inline std::vector<unsigned char> checkpoint_payload(std::vector<unsigned char> bytes,
                                                     const std::string& file) {
  if (bytes.size() < checkpoint_header_size) {
    throw std::runtime_error("checkpoint " + file + ": truncated: " + std::to_string(bytes.size()) +
                             " bytes, the header alone needs " +
                             std::to_string(checkpoint_header_size));
  }
  if (std::memcmp(bytes.data(), checkpoint_magic, 8) != 0) {
    throw std::runtime_error("checkpoint " + file + ": not a grainpack checkpoint (bad magic)");
  }
  CheckpointReader header(bytes.data() + 8, 24, file);
  const std::uint32_t version = header.u32();
  header.u32();
  const std::uint64_t length = header.u64();
  const std::uint64_t stored_hash = header.u64();
  if (version != checkpoint_version) {
    // Version 1 lacks the grain tags and stores polyhedra inexactly: reading it would silently
    // tag every grain 0 and break the bit-for-bit restart, so it is refused.
    throw std::runtime_error("checkpoint " + file + ": format version " + std::to_string(version) +
                             ", this build reads version " + std::to_string(checkpoint_version) +
                             (version == 1 ? " (version 1 has no grain tags and stores polyhedra "
                                             "inexactly; write the checkpoint again with this build)"
                                           : ""));
  }
  const std::size_t payload = bytes.size() - checkpoint_header_size;
  if (length != payload) {
    throw std::runtime_error("checkpoint " + file + ": " +
                             (length > payload ? "truncated" : "trailing bytes") +
                             ": the header announces " + std::to_string(length) +
                             " payload bytes, the file holds " + std::to_string(payload));
  }
  const std::uint64_t hash = fnv1a64(bytes.data() + checkpoint_header_size, payload);
  if (hash != stored_hash) {
    throw std::runtime_error("checkpoint " + file + ": checksum mismatch (stored " +
                             std::to_string(stored_hash) + ", computed " + std::to_string(hash) +
                             "): the payload is corrupt");
  }
  bytes.erase(bytes.begin(), bytes.begin() + checkpoint_header_size);
  return bytes;
}

/// The 32-byte header for `payload`.
inline std::vector<unsigned char> checkpoint_header(const std::vector<unsigned char>& payload) {
  CheckpointWriter header;
  header.bytes(checkpoint_magic, 8);
  header.u32(checkpoint_version);
  header.u32(0);
  header.u64(payload.size());
  header.u64(fnv1a64(payload.data(), payload.size()));
  return header.buffer();
}

inline std::vector<unsigned char> read_checkpoint_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("checkpoint " + file + ": cannot open for reading");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("checkpoint " + file + ": read error");
  return checkpoint_payload(std::move(bytes), file);
}

/// The payload save_checkpoint writes for `world` and `extra`.
template <Shape... Ws, class... Extra>
std::vector<unsigned char> checkpoint_payload_of(const World<Ws...>& world, const Extra&... extra) {
  CheckpointWriter writer;
  writer(WorldShapes<World<Ws...>>::names());
  WorldDef def = world.def();
  std::vector<Material> materials = world.materials();
  visit_configuration(std::as_const(def), std::as_const(materials), writer);
  world.save_state(writer);
  writer.u64(sizeof...(Extra));
  (visit_extra(writer, extra), ...);
  return writer.buffer();
}

/// Checks what World::load_state reads without checking, as far as the World's public state
/// shows it: the domain (the constructor checked the stored WorldDef's; the state carries its
/// own), and per particle a material in range, ids that are a permutation of 0..n-1, a finite
/// state and positive masses, moments and radii. A corrupt state fails here, not in a later step.
template <Shape... Ws>
void check_loaded_world(const World<Ws...>& world, const CheckpointReader& reader) {
  try {
    const World<Ws...> same_configuration(world.def(), world.materials());
  } catch (const std::invalid_argument& error) {
    reader.fail(std::string("the state's configuration: ") + error.what());
  }
  std::vector<bool> seen(world.size(), false);
  std::size_t total = 0;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto check_set = [&](const auto& set, std::string_view type) {
    total += set.size();
    for (std::size_t i = 0; i < set.size(); ++i) {
      const std::string particle = std::string(type) + " " + std::to_string(i);
      if (set.material[i] >= world.materials().size()) {
        reader.fail(particle + ": material " + std::to_string(set.material[i]) + " of " +
                    std::to_string(world.materials().size()));
      }
      if (set.id[i] >= seen.size() || seen[set.id[i]]) {
        reader.fail(particle + ": id " + std::to_string(set.id[i]) + " is out of range or repeated");
      }
      seen[set.id[i]] = true;
      const bool finite = set.position[i].allFinite() && set.orientation[i].coeffs().allFinite() &&
                          set.orientation[i].norm() > 0.0 && set.velocity[i].allFinite() &&
                          set.angular_velocity[i].allFinite() && set.angular_momentum[i].allFinite() &&
                          set.force[i].allFinite() && set.torque[i].allFinite() &&
                          set.principal_to_body[i].coeffs().allFinite();
      if (!finite) reader.fail(particle + ": a non-finite state");
      if (!(positive(set.inverse_mass[i]) && positive(set.inverse_moments[i].minCoeff()) &&
            std::isfinite(set.inverse_moments[i].maxCoeff()) && positive(set.bounding_radius[i]) &&
            positive(set.contact_radius[i]))) {
        reader.fail(particle + ": a mass, moment or radius not finite and > 0");
      }
    }
  };
  (check_set(world.template particles<Ws>(), ShapeCodec<Ws>::name), ...);
  if (total != world.size()) {
    reader.fail(std::to_string(total) + " particles in the sets, " + std::to_string(world.size()) +
                " in the id table");
  }
}

/// The World and extra objects of a checked payload (see checkpoint_payload); `file` names it
/// in errors.
template <class W, class... Extra>
W read_world_payload(const std::vector<unsigned char>& payload, const std::string& file,
                     const W* keep, std::size_t* inexact, Extra&... extra) {
  CheckpointReader reader(payload.data(), payload.size(), file);
  std::vector<std::string> names;
  reader(names);
  const std::vector<std::string> expected = WorldShapes<W>::names();
  if (names != expected) {
    throw std::runtime_error("checkpoint " + file + ": holds shape types (" +
                             joined(names) + "), the World has (" + joined(expected) + ")");
  }
  WorldDef def;
  std::vector<Material> materials;
  visit_configuration(def, materials, reader);
  if (keep != nullptr) {  // threads are the machine's, not the state's: restore keeps the World's
    def.threads = keep->def().threads;
    def.parallel_for = keep->def().parallel_for;
  }
  W world = [&] {
    try {
      return W(def, materials);
    } catch (const std::invalid_argument& error) {
      reader.fail(std::string("configuration: ") + error.what());
    }
  }();
  if (keep != nullptr) {
    [&]<Shape... Ws>(const World<Ws...>& own) {
      (reader.keep_shapes(own.template particles<Ws>().shape), ...);
    }(*keep);
  }
  world.load_state(reader);
  check_loaded_world(world, reader);
  std::uint64_t extras = reader.u64();
  if (extras != sizeof...(Extra)) {
    throw std::runtime_error("checkpoint " + file + ": holds " + std::to_string(extras) +
                             " protocol objects, the caller asked for " +
                             std::to_string(sizeof...(Extra)));
  }
  (visit_extra(reader, extra), ...);
  if (!reader.at_end()) reader.fail("unread bytes after the last object");
  if (inexact != nullptr) *inexact = reader.inexact_shapes();
  return world;
}

template <class W, class... Extra>
W read_world(const std::filesystem::path& path, const W* keep, std::size_t* inexact,
             Extra&... extra) {
  return read_world_payload<W>(read_checkpoint_file(path), path.string(), keep, inexact, extra...);
}

}  // namespace detail

/// Writes `world` and the `extra` objects (protocol states such as CompactionState, and Rng
/// generators) to `path` atomically: a temporary file in the same directory, then renamed over
/// `path`. Throws std::runtime_error naming the file on any I/O failure.
template <Shape... Ws, class... Extra>
void save_checkpoint(const std::filesystem::path& path, const World<Ws...>& world,
                     const Extra&... extra) {
  const std::vector<unsigned char> payload = detail::checkpoint_payload_of(world, extra...);
  const std::vector<unsigned char> header = detail::checkpoint_header(payload);

  const std::string file = path.string();
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("checkpoint " + file + ": cannot create " + temporary.string());
    out.write(reinterpret_cast<const char*>(header.data()), static_cast<std::streamsize>(header.size()));
    out.write(reinterpret_cast<const char*>(payload.data()), static_cast<std::streamsize>(payload.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error("checkpoint " + file + ": write failed (disk full?)");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("checkpoint " + file + ": cannot rename the temporary file: " +
                             error.message());
  }
}

/// Reads a World of type W (World<Shapes...> with the stored shape types) and the `extra`
/// objects, in the order they were saved. Shapes are rebuilt by their ShapeCodec, exactly for
/// Sphere, Ellipsoid and ConvexPolyhedron, so that a fresh World in a new process continues bit
/// for bit (a host codec may report inexact shapes, counted in *inexact_shapes).
/// Throws std::runtime_error naming the file if it is missing, truncated, of another format
/// version, fails its checksum, or does not match W and the extra objects.
template <class W, class... Extra>
W load_checkpoint(const std::filesystem::path& path, Extra&... extra) {
  return detail::read_world<W>(path, nullptr, nullptr, extra...);
}
/// load_checkpoint, also reporting how many shapes were rebuilt inexactly.
template <class W, class... Extra>
W load_checkpoint(const std::filesystem::path& path, std::size_t& inexact_shapes, Extra&... extra) {
  return detail::read_world<W>(path, nullptr, &inexact_shapes, extra...);
}

/// Restores `world` from the checkpoint while keeping its own shapes, which must encode exactly as
/// the stored ones (same particles in the same order; e.g. rebuilt by the same seeded setup): the
/// restart is then bit for bit for every shape type, polyhedra included.
template <Shape... Ws, class... Extra>
void restore_checkpoint(const std::filesystem::path& path, World<Ws...>& world, Extra&... extra) {
  world = detail::read_world<World<Ws...>>(path, &world, nullptr, extra...);
}

}  // namespace grainpack
