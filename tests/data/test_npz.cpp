#include <gtest/gtest.h>

#include "ompl_ddp/data/npz.h"

using namespace ompl_ddp::data;

TEST(Npy, RoundTripAndHeaderAlignment) {
  const std::vector<float> v = {1.5f, -2.0f, 3.25f, 0.0f, 7.0f, 8.0f};
  const std::string bytes = encodeNpy(makeArray(v, {2, 3}));
  // numpy pads the header so that the data starts on a 64-byte boundary.
  const std::size_t header = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  EXPECT_EQ((10 + header) % 64, 0u);
  EXPECT_NE(bytes.find("'shape': (2, 3)"), std::string::npos);
  const NpyArray a = decodeNpy(bytes, "x");
  EXPECT_EQ(a.dtype, "<f4");
  EXPECT_EQ(a.shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(toFloats(a, "x"), v);
}

TEST(Npy, DoublesConvertAndTruncationIsRefused) {
  const std::vector<double> v = {1.0, 2.0, 3.0};
  const std::string bytes = encodeNpy(makeArray(v, {3}));
  EXPECT_EQ(toFloats(decodeNpy(bytes, "x"), "x"), (std::vector<float>{1, 2, 3}));
  EXPECT_THROW(decodeNpy(bytes.substr(0, bytes.size() - 1), "x"), FormatError);
  EXPECT_THROW(decodeNpy("not numpy at all", "x"), FormatError);
}

TEST(Npz, RoundTripWithCrcCheck) {
  NpzMembers m{{"a.npy", encodeNpy(makeArray(std::vector<float>{1, 2}, {2}))}, {"meta.json", "{\"k\": 1}"}};
  const std::string zip = encodeNpz(m);
  EXPECT_EQ(decodeNpz(zip, "z"), m);
  std::string corrupt = zip;
  corrupt[40] ^= 0x55;  // inside the first member's data
  try {
    decodeNpz(corrupt, "z.npz");
    FAIL() << "corruption not detected";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC-32"), std::string::npos) << e.what();
  }
  EXPECT_THROW(decodeNpz(zip.substr(0, zip.size() / 2), "z"), FormatError);
  EXPECT_THROW(decodeNpz("PK", "z"), FormatError);
}

// Found by fuzz_dataset: a zip64 locator whose offset (0xf8ffff...) makes offset + length wrap
// past 2^64; every offset read from the file is checked without adding to it.
TEST(Npz, OffsetsNearTwoToTheSixtyFourAreRefusedNotWrapped) {
  const std::string bytes("\x50\x4b\x03\x04\x5b\x00\x6e\x73\x65\x00\x79\x50\x4b\x06\x07\x70\x00\xfa\x00\xff\xff\xff\xff\xff\xff\xff\xff\x2e\x6e\x70\x79\x50\x4b\x05\x06\x00\xff\xff\xff\xff\xfa\xff\xff\xf8\x00\xa2\xa2\xa2\x24\xa2\xa2\xa2\xa2\x00\x00", 55);
  try {
    decodeNpz(bytes, "f.npz");
    FAIL() << "accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("f.npz: corrupt zip64 archive"), std::string::npos) << e.what();
  }
}
