// The checked HDF5 reader (io/hdf5_reader.h): every object's class, rank, shape and range is
// checked before it is read, and a refusal is an InputError naming the file and the object. The
// files are written here with HDF5's C API, each object of a class or shape the reader must refuse.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <type_traits>

#include "racsim/core/error.h"
#include "racsim/io/hdf5_reader.h"
#include "racsim/io/hdf5_util.h"

namespace racsim::io {
namespace {

namespace fs = std::filesystem;

class H5ReaderTest : public ::testing::Test {
 protected:
  fs::path path = fs::temp_directory_path() / ("racsim_h5reader_" + std::to_string(::getpid()) + ".h5");
  void SetUp() override {
    h5_init();
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    h5_attr(f, "name", std::string("racsim"));
    h5_attr(f, "count", std::uint64_t{7});
    h5_attr(f, "list", std::vector<std::string>{"a", "b"});
    const std::uint64_t pair[2] = {1, 2};
    attr_array(f, "pair", H5T_NATIVE_UINT64, 2, pair);
    const std::int64_t minus = -3;
    attr_array(f, "minus", H5T_NATIVE_INT64, 0, &minus);
    std::vector<const char*> many(64, "rad");
    const hid_t t = h5_vlen_string();
    attr_array(f, "units", t, 64, many.data());
    H5Tclose(t);
    const hid_t g = H5Gcreate2(f, "runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    h5_put_doubles(g, "x", {1, 2, 3, 4, 5, 6}, 2, {});
    h5_put_strings(g, "s", {"p", "q", "r"}, {});
    const std::int64_t signed_v[3] = {0, -1, 2};
    h5_put(g, "signed", H5T_STD_I64LE, H5T_NATIVE_INT64, signed_v, 3, 0, {});
    h5_put_doubles(g, "y", {0.5, 1.5, 2.5, 3.5, 4.5}, 0, {});
    const std::uint64_t u[5] = {10, 11, 12, 13, 14};
    h5_put(g, "u", H5T_STD_U64LE, H5T_NATIVE_UINT64, u, 5, 0, {});
    H5Gclose(g);
    H5Fclose(f);
  }
  void TearDown() override { fs::remove(path); }
  static void attr_array(hid_t obj, const char* name, hid_t type, hsize_t n, const void* data) {
    const hid_t sp = n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, data);
    H5Aclose(a), H5Sclose(sp);
  }
  // The message of the InputError f throws, or "(no error)".
  template <class F>
  std::string error(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST_F(H5ReaderTest, ReadsWhatIsThereAsItIs) {
  const H5Reader h(path.string());
  EXPECT_EQ(h.attr_string("/", "name"), "racsim");
  EXPECT_EQ(h.attr_u64("/", "count", 0, 10), 7u);
  EXPECT_EQ(h.attr_strings("/", "list", 10), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(h.doubles("/runs", "x", 3, 2), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(h.strings("/runs", "s", 3), (std::vector<std::string>{"p", "q", "r"}));
  EXPECT_EQ(h.dataset_class("/runs", "s"), H5T_STRING);
}

// The rows [first, first + count) of a dataset (a hyperslab; a summary read a block at a time)
// are those of the whole read, for every start and length, of rank 1 and 2, doubles, integers
// (unsigned, and signed with a negative row outside or inside the range) and strings; a range
// beyond the dataset's rows is a logic_error (the caller's bug), its shape still checked first.
TEST_F(H5ReaderTest, ReadsAnyRangeOfRowsAsTheSameRowsOfTheWhole) {
  const H5Reader h(path.string());
  const auto x = h.doubles("/runs", "x", 3, 2), y = h.doubles("/runs", "y", 5);
  const auto u = h.u64s("/runs", "u", 5);
  const auto s = h.strings("/runs", "s", 3);
  ASSERT_EQ(y.size(), 5u);
  ASSERT_EQ(u, (std::vector<std::uint64_t>{10, 11, 12, 13, 14}));
  auto part = [](const auto& v, std::size_t first, std::size_t count, std::size_t width = 1) {
    return std::decay_t<decltype(v)>(v.begin() + static_cast<std::ptrdiff_t>(first * width),
                                     v.begin() + static_cast<std::ptrdiff_t>((first + count) * width));
  };
  for (std::size_t first = 0; first <= 5; ++first)
    for (std::size_t count = 0; first + count <= 5; ++count) {
      EXPECT_EQ(h.doubles("/runs", "y", 5, 0, first, count), part(y, first, count)) << first << " " << count;
      EXPECT_EQ(h.u64s("/runs", "u", 5, first, count), part(u, first, count)) << first << " " << count;
      if (first + count > 3) continue;
      EXPECT_EQ(h.doubles("/runs", "x", 3, 2, first, count), part(x, first, count, 2)) << first << " " << count;
      EXPECT_EQ(h.strings("/runs", "s", 3, first, count), part(s, first, count)) << first << " " << count;
    }
  EXPECT_EQ(h.u64s("/runs", "signed", 3, 2, 1), (std::vector<std::uint64_t>{2}));
  EXPECT_NE(error([&] { h.u64s("/runs", "signed", 3, 1, 2); }).find("found -1 at row 1"), std::string::npos);
  EXPECT_THROW(h.doubles("/runs", "x", 3, 2, 2, 2), std::logic_error);
  EXPECT_THROW(h.doubles("/runs", "y", 5, 0, 6, 0), std::logic_error);
  EXPECT_THROW(h.u64s("/runs", "u", 5, 4, 2), std::logic_error);
  EXPECT_THROW(h.strings("/runs", "s", 3, 0, 4), std::logic_error);
  EXPECT_THROW(h.strings("/runs", "s", 3, SIZE_MAX, 2), std::logic_error);
  EXPECT_EQ(error([&] { h.doubles("/runs", "x", 4, 2, 0, 9); }).find(path.string() + ": /runs/x: expected numbers of shape (4, 2)"), 0u);
}

TEST_F(H5ReaderTest, RefusesAnArrayWhereAScalarIsMeant) {
  const H5Reader h(path.string());
  const std::string p = path.string();
  EXPECT_EQ(error([&] { h.attr_u64("/", "pair", 0, 10); }),
            p + ": attribute pair of /: expected a scalar integer, found an integer attribute of rank 1 and shape (2)");
  EXPECT_EQ(error([&] { h.attr_string("/", "units"); }),
            p + ": attribute units of /: expected a scalar string, found a string attribute of rank 1 and shape (64)");
  EXPECT_EQ(error([&] { h.attr_u64("/", "name", 0, 10); }),
            p + ": attribute name of /: expected a scalar integer, found a string attribute (scalar)");
  EXPECT_EQ(error([&] { h.attr_strings("/", "units", 8); }),
            p + ": attribute units of /: expected at most 8 strings, found a string attribute of rank 1 and shape (64)");
}

TEST_F(H5ReaderTest, RefusesValuesOutOfRangeOrOfTheWrongSign) {
  const H5Reader h(path.string());
  EXPECT_NE(error([&] { h.attr_u64("/", "count", 8, 9); }).find("expected an integer from 8 to 9, found 7"), std::string::npos);
  EXPECT_NE(error([&] { h.attr_u64("/", "minus", 0, 9); }).find("expected an integer from 0 to 9, found -3"), std::string::npos);
  EXPECT_NE(error([&] { h.u64s("/runs", "signed", 3); }).find("/runs/signed: expected non-negative integers, found -1 at row 1"),
            std::string::npos);
}

TEST_F(H5ReaderTest, RefusesADatasetOfAnotherShapeOrClass) {
  const H5Reader h(path.string());
  const std::string p = path.string();
  EXPECT_EQ(error([&] { h.doubles("/runs", "x", 2, 3); }),
            p + ": /runs/x: expected numbers of shape (2, 3), found a float dataset of rank 2 and shape (3, 2)");
  EXPECT_EQ(error([&] { h.doubles("/runs", "x", 6); }),
            p + ": /runs/x: expected numbers of shape (6), found a float dataset of rank 2 and shape (3, 2)");
  EXPECT_EQ(error([&] { h.u64s("/runs", "s", 3); }),
            p + ": /runs/s: expected integers of shape (3), found a string dataset of rank 1 and shape (3)");
  EXPECT_EQ(error([&] { h.strings("/runs", "x", 3); }).find(p + ": /runs/x: expected strings"), 0u);
  EXPECT_EQ(error([&] { h.doubles("/runs", "none", 1); }), p + ": /runs/none: missing");
}

TEST_F(H5ReaderTest, ANameFromTheFileCannotReachElsewhere) {
  const H5Reader h(path.string());
  EXPECT_NE(error([&] { h.doubles("/runs", "/runs/x", 3, 2); }).find("is not one link name"), std::string::npos);
  EXPECT_NE(error([&] { h.strings("/runs", "..", 1); }).find("is not one link name"), std::string::npos);
  EXPECT_FALSE(h.has_attr("/", "a/b"));
}

TEST_F(H5ReaderTest, AFileThatIsNotHdf5OrNotRegular) {
  const fs::path text = path.string() + ".txt";
  std::ofstream(text) << "not HDF5\n";
  EXPECT_NE(error([&] { H5Reader r(text.string()); }).find(": cannot open as HDF5"), std::string::npos);
  fs::remove(text);
  EXPECT_NE(error([&] { H5Reader r(fs::temp_directory_path().string()); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(error([&] { H5Reader r("/nonexistent/x.h5"); }).find("cannot open: No such file or directory"), std::string::npos);
}

}  // namespace
}  // namespace racsim::io
