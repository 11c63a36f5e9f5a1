#include "ompl_ddp/data/npz.h"

#include <cstring>
#include <sstream>

#include <zlib.h>

namespace ompl_ddp::data {

namespace {

void put16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>(v >> 8));
}
void put32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
std::uint32_t get(const std::string& s, std::size_t at, int bytes, const std::string& what) {
  // Written so that no offset read from the file (up to 2^64 - 1) can wrap the sum.
  if (at > s.size() || s.size() - at < static_cast<std::size_t>(bytes)) throw FormatError(what + ": truncated zip archive");
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}
std::uint64_t get64(const std::string& s, std::size_t at, const std::string& what) {
  return get(s, at, 4, what) | (static_cast<std::uint64_t>(get(s, at + 4, 4, what)) << 32);
}

std::uint32_t crc(const std::string& bytes) {
  uLong c = crc32(0L, Z_NULL, 0);
  const auto* data = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t left = bytes.size();
  while (left > 0) {
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    c = crc32(c, data, chunk);
    data += chunk;
    left -= chunk;
  }
  return static_cast<std::uint32_t>(c);
}

// The value text of 'key' in a .npy header dict: "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }".
std::string headerValue(const std::string& header, const std::string& key, const std::string& what) {
  const std::string quoted = "'" + key + "'";
  const std::size_t at = header.find(quoted);
  if (at == std::string::npos) throw FormatError(what + ": .npy header has no " + key);
  std::size_t i = header.find(':', at + quoted.size());
  if (i == std::string::npos) throw FormatError(what + ": .npy header is malformed near " + key);
  ++i;
  while (i < header.size() && header[i] == ' ') ++i;
  std::size_t end = i;
  if (i < header.size() && header[i] == '(') {
    end = header.find(')', i);
    if (end == std::string::npos) throw FormatError(what + ": .npy header is malformed near " + key);
    ++end;
  } else if (i < header.size() && header[i] == '\'') {
    end = header.find('\'', i + 1);
    if (end == std::string::npos) throw FormatError(what + ": .npy header is malformed near " + key);
    ++end;
  } else {
    while (end < header.size() && header[end] != ',' && header[end] != '}' && header[end] != ' ') ++end;
  }
  return header.substr(i, end - i);
}

std::size_t dtypeSize(const std::string& dtype) {
  if (dtype == "<f4") return 4;
  if (dtype == "<f8" || dtype == "<i8") return 8;
  if (dtype == "|u1") return 1;
  return 0;
}

}  // namespace

std::int64_t NpyArray::elements() const {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

std::size_t NpyArray::itemSize() const { return dtypeSize(dtype); }

NpyArray makeArray(const std::vector<float>& values, std::vector<std::int64_t> shape) {
  NpyArray a{"<f4", std::move(shape), {}};
  a.bytes.assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  return a;
}

NpyArray makeArray(const std::vector<double>& values, std::vector<std::int64_t> shape) {
  NpyArray a{"<f8", std::move(shape), {}};
  a.bytes.assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
  return a;
}

std::vector<float> toFloats(const NpyArray& a, const std::string& what) {
  const auto n = static_cast<std::size_t>(a.elements());
  std::vector<float> out(n);
  if (a.dtype == "<f4") {
    std::memcpy(out.data(), a.bytes.data(), n * sizeof(float));
  } else if (a.dtype == "<f8") {
    for (std::size_t i = 0; i < n; ++i) {
      double v;
      std::memcpy(&v, a.bytes.data() + i * sizeof(double), sizeof(double));
      out[i] = static_cast<float>(v);
    }
  } else {
    throw FormatError(what + ": expected a float32 or float64 array, got dtype '" + a.dtype + "'");
  }
  return out;
}

std::string encodeNpy(const NpyArray& a) {
  std::ostringstream header;
  header << "{'descr': '" << a.dtype << "', 'fortran_order': False, 'shape': (";
  for (std::size_t i = 0; i < a.shape.size(); ++i) header << a.shape[i] << (a.shape.size() == 1 || i + 1 < a.shape.size() ? ", " : "");
  header << "), }";
  std::string h = header.str();
  // magic(6) + version(2) + length(2) + header, padded with spaces to a multiple of 64, '\n' last.
  const std::size_t total = 10 + h.size() + 1;
  h.append((64 - total % 64) % 64, ' ');
  h.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  put16(out, static_cast<std::uint16_t>(h.size()));
  out += h;
  out += a.bytes;
  return out;
}

NpyArray decodeNpy(const std::string& bytes, const std::string& what) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw FormatError(what + ": not a .npy array");
  const int major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0;
  std::size_t offset = 0;
  if (major == 1) {
    header_len = get(bytes, 8, 2, what);
    offset = 10;
  } else if (major == 2 || major == 3) {
    header_len = get(bytes, 8, 4, what);
    offset = 12;
  } else {
    throw FormatError(what + ": unsupported .npy version " + std::to_string(major));
  }
  if (offset + header_len > bytes.size()) throw FormatError(what + ": truncated .npy header");
  const std::string header = bytes.substr(offset, header_len);
  NpyArray a;
  a.dtype = headerValue(header, "descr", what);
  if (a.dtype.size() < 2 || a.dtype.front() != '\'' || a.dtype.back() != '\'') throw FormatError(what + ": .npy descr is not a string");
  a.dtype = a.dtype.substr(1, a.dtype.size() - 2);
  if (a.dtype == "<u1") a.dtype = "|u1";
  if (dtypeSize(a.dtype) == 0) throw FormatError(what + ": unsupported dtype '" + a.dtype + "'");
  const std::string fortran = headerValue(header, "fortran_order", what);
  if (fortran == "True") throw FormatError(what + ": Fortran-ordered arrays are not supported");
  if (fortran != "False") throw FormatError(what + ": bad fortran_order in .npy header");
  std::string dims = headerValue(header, "shape", what);
  if (dims.size() < 2 || dims.front() != '(' || dims.back() != ')') throw FormatError(what + ": .npy shape is not a tuple");
  dims = dims.substr(1, dims.size() - 2);
  for (char& c : dims) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(dims);
  std::string token;
  while (in >> token) {
    if (token.size() > 15 || token.find_first_not_of("0123456789") != std::string::npos) {
      throw FormatError(what + ": bad dimension '" + token + "' in .npy shape");
    }
    a.shape.push_back(std::stoll(token));
  }
  const std::size_t data_at = offset + header_len;
  // Guard the multiplication against absurd shapes before trusting it.
  long double expect = static_cast<long double>(dtypeSize(a.dtype));
  for (auto dim : a.shape) expect *= static_cast<long double>(dim);
  if (expect != static_cast<long double>(bytes.size() - data_at)) {
    throw FormatError(what + ": holds " + std::to_string(bytes.size() - data_at) + " data bytes, its shape needs " +
                      std::to_string(static_cast<double>(expect)) + " (truncated or corrupt)");
  }
  a.bytes = bytes.substr(data_at);
  return a;
}

std::string encodeNpz(const NpzMembers& members) {
  std::string out;
  std::string central;
  for (const auto& member : members) {
    const std::string& name = member.first;
    const std::string& data = member.second;
    if (data.size() >= 0xffffffffu) throw FormatError(name + ": member too large for this writer");
    const std::uint32_t c = crc(data);
    const auto offset = static_cast<std::uint32_t>(out.size());
    // What the local header and the central directory entry share, from "version needed" to
    // the extra field's length: stored (method 0), fixed DOS time for byte-identical output.
    const auto entry = [&](std::string& to) {
      put16(to, 20);
      put16(to, 0);
      put16(to, 0);
      put16(to, 0);
      put16(to, 0x21);
      put32(to, c);
      put32(to, static_cast<std::uint32_t>(data.size()));
      put32(to, static_cast<std::uint32_t>(data.size()));
      put16(to, static_cast<std::uint16_t>(name.size()));
      put16(to, 0);
    };
    put32(out, 0x04034b50);  // local file header
    entry(out);
    out += name;
    out += data;
    put32(central, 0x02014b50);  // central directory entry
    put16(central, 20);          // version made by
    entry(central);
    put16(central, 0);  // comment length
    put16(central, 0);  // disk
    put16(central, 0);  // internal attributes
    put32(central, 0);  // external attributes
    put32(central, offset);
    central += name;
  }
  const auto central_at = static_cast<std::uint32_t>(out.size());
  out += central;
  put32(out, 0x06054b50);
  put16(out, 0);
  put16(out, 0);
  put16(out, static_cast<std::uint16_t>(members.size()));
  put16(out, static_cast<std::uint16_t>(members.size()));
  put32(out, static_cast<std::uint32_t>(central.size()));
  put32(out, central_at);
  put16(out, 0);
  return out;
}

NpzMembers decodeNpz(const std::string& bytes, const std::string& what) {
  if (bytes.size() < 22 || get(bytes, 0, 4, what) != 0x04034b50) throw FormatError(what + ": not an .npz (zip) archive");
  // End of central directory: the last signature within the final 64 KiB + 22 bytes.
  std::size_t eocd = std::string::npos;
  const std::size_t lowest = bytes.size() > 65557 ? bytes.size() - 65557 : 0;
  for (std::size_t at = bytes.size() - 22 + 1; at-- > lowest;) {
    if (get(bytes, at, 4, what) == 0x06054b50) {
      eocd = at;
      break;
    }
  }
  if (eocd == std::string::npos) throw FormatError(what + ": truncated .npz archive (no central directory)");
  std::uint64_t count = get(bytes, eocd + 10, 2, what);
  std::uint64_t central_at = get(bytes, eocd + 16, 4, what);
  if (central_at == 0xffffffffu || count == 0xffffu) {
    // Zip64 end of central directory locator sits right before the classic record.
    if (eocd < 20 || get(bytes, eocd - 20, 4, what) != 0x07064b50) throw FormatError(what + ": corrupt zip64 archive");
    const std::uint64_t z64 = get64(bytes, eocd - 12, what);
    if (z64 > bytes.size() || bytes.size() - z64 < 56 || get(bytes, z64, 4, what) != 0x06064b50) {
      throw FormatError(what + ": corrupt zip64 archive");
    }
    count = get64(bytes, z64 + 32, what);
    central_at = get64(bytes, z64 + 48, what);
  }
  NpzMembers members;
  std::size_t at = central_at;
  for (std::uint64_t i = 0; i < count; ++i) {
    if (get(bytes, at, 4, what) != 0x02014b50) throw FormatError(what + ": corrupt central directory");
    const std::uint32_t method = get(bytes, at + 10, 2, what);
    const std::uint32_t c = get(bytes, at + 16, 4, what);
    std::uint64_t csize = get(bytes, at + 20, 4, what);
    std::uint64_t usize = get(bytes, at + 24, 4, what);
    const std::size_t name_len = get(bytes, at + 28, 2, what);
    const std::size_t extra_len = get(bytes, at + 30, 2, what);
    const std::size_t comment_len = get(bytes, at + 32, 2, what);
    std::uint64_t local = get(bytes, at + 42, 4, what);
    if (bytes.size() - at < 46 + name_len) throw FormatError(what + ": truncated central directory");  // at < size: read above
    const std::string name = bytes.substr(at + 46, name_len);
    // Zip64 extra field: the 64-bit values present are those whose 32-bit field is 0xffffffff.
    std::size_t x = at + 46 + name_len;
    const std::size_t x_end = x + extra_len;
    while (x + 4 <= x_end) {
      const std::uint32_t id = get(bytes, x, 2, what);
      const std::uint32_t len = get(bytes, x + 2, 2, what);
      if (id == 0x0001) {
        std::size_t f = x + 4;
        if (usize == 0xffffffffu) { usize = get64(bytes, f, what); f += 8; }
        if (csize == 0xffffffffu) { csize = get64(bytes, f, what); f += 8; }
        if (local == 0xffffffffu) { local = get64(bytes, f, what); f += 8; }
      }
      x += 4 + len;
    }
    if (method != 0) {
      throw FormatError(what + ": member '" + name + "' is compressed; save with np.savez, not np.savez_compressed");
    }
    if (csize != usize) throw FormatError(what + ": member '" + name + "' has inconsistent sizes");
    if (get(bytes, local, 4, what) != 0x04034b50) throw FormatError(what + ": corrupt local header of '" + name + "'");
    const std::size_t data_at = local + 30 + get(bytes, local + 26, 2, what) + get(bytes, local + 28, 2, what);
    if (data_at > bytes.size() || bytes.size() - data_at < csize) throw FormatError(what + ": member '" + name + "' is truncated");
    std::string data = bytes.substr(data_at, csize);
    if (crc(data) != c) throw FormatError(what + ": member '" + name + "' fails its CRC-32 check (corrupt file)");
    members[name] = std::move(data);
    at += 46 + name_len + extra_len + comment_len;
  }
  return members;
}

}  // namespace ompl_ddp::data
