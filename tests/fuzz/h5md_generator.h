#pragma once
// A structured generator for the H5MD reader's fuzz target: the fuzz input
// does not hold the file's bytes (HDF5 itself is not instrumented and is
// known to crash on some corrupted files) but steers how a small H5MD file
// with shakebox's groups (traj/layout.h) is written: which datasets are
// missing, have another type, rank or shape, huge dimensions, NaN, negative
// or inconsistent values, odd attributes, or belong to another program's
// layout. Every choice reads 0 when the input runs out, and choice 0 is always
// the well-formed one, so an empty input writes a valid trajectory.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace shakebox::fuzz {

class H5mdGenerator {
 public:
  explicit H5mdGenerator(FuzzedDataProvider& in) : in_(in) {}

  // Writes the file; returns false when HDF5 could not create it.
  bool write(const std::string& path) {
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0) return false;
    layout_ = pick(8);  // 0: shakebox; others: other programs' layouts
    n_ = pickOf<std::size_t>({3, 0, 1, 5, 17});
    frames_ = pickOf<std::size_t>({4, 0, 1, 2, 9});
    samples_ = pickOf<std::size_t>({6, 0, 1, 3, 11});
    dim_ = layout_ == 1 ? 3 : 2;
    switch (layout_) {
      case 2:  // a plain HDF5 file of some experiment
        group("/experiment");
        dataset(
            "/experiment/data", kF64, {5}, [](std::size_t i) { return double(i); }, "m");
        break;
      case 3:  // an empty HDF5 file
        break;
      case 4:  // a shakebox analysis file's root, no particles
        attribute(file_, "format", "shakebox analysis");
        group("/velocity_field");
        dataset(
            "/velocity_field/vx", kF64, {3, 4}, [](std::size_t i) { return double(i); }, "");
        break;
      case 5:  // /particles/all is a dataset, not a group
        group("/particles");
        dataset(
            "/particles/all", kF64, {3}, [](std::size_t i) { return double(i); }, "");
        break;
      case 6:  // another particle group name (H5MD allows any)
        particles("/particles/atoms");
        observables();
        break;
      default:  // 0 shakebox, 1 three dimensions, 7 shakebox without parameters
        particles("/particles/all");
        observables();
        if (layout_ != 7) parameters();
    }
    // A few extra objects anywhere: H5MD allows them, readers must ignore them.
    for (int k = 0, extra = pick(3); k < extra; ++k) {
      const std::string name = "/extra" + std::to_string(k);
      dataset(
          name.c_str(), kF64, {std::size_t(pick(4))}, [](std::size_t) { return 1.0; }, "");
    }
    H5Fclose(file_);
    file_ = -1;
    return true;
  }

 private:
  enum Elem { kF64, kI32, kI64 };
  using Values = std::function<double(std::size_t)>;

  int pick(int n) { return in_.ConsumeIntegralInRange<int>(0, n - 1); }
  template <class T>
  T pickOf(std::initializer_list<T> options) {
    const int k = pick(static_cast<int>(options.size()));
    return *(options.begin() + k);
  }

  void group(const char* path) {
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t g = H5Gcreate2(file_, path, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    if (g >= 0) H5Gclose(g);
    H5Pclose(lcpl);
  }

  // A string attribute: scalar fixed-length (the well-formed one), or variable
  // length, an array of strings, a number, or absent.
  void attribute(hid_t object, const char* name, const std::string& value) {
    const int how = pick(6);
    if (how == 4) return;  // absent
    hid_t space = -1, type = -1;
    if (how == 3) {  // a number where a string belongs
      space = H5Screate(H5S_SCALAR);
      hid_t a = H5Acreate2(object, name, H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT);
      const int v = 7;
      if (a >= 0) {
        H5Awrite(a, H5T_NATIVE_INT, &v);
        H5Aclose(a);
      }
      H5Sclose(space);
      return;
    }
    if (how == 1 || how == 5) {  // variable length, scalar or [3]
      type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, H5T_VARIABLE);
      const hsize_t three = 3;
      space = how == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &three, nullptr);
      hid_t a = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
      const char* texts[3] = {value.c_str(), "b", "c"};
      if (a >= 0) {
        H5Awrite(a, type, texts);
        H5Aclose(a);
      }
    } else {  // fixed length, scalar or [3]
      type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, value.size() + 1);
      const hsize_t three = 3;
      space = how == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &three, nullptr);
      std::string buffer(3 * (value.size() + 1), '\0');
      for (int k = 0; k < 3; ++k)
        std::memcpy(&buffer[k * (value.size() + 1)], value.data(), value.size());
      hid_t a = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0) {
        H5Awrite(a, type, buffer.data());
        H5Aclose(a);
      }
    }
    H5Tclose(type);
    H5Sclose(space);
  }

  // A file type that is not the expected one.
  hid_t wrongType() {
    switch (pick(9)) {
      case 0:
        return H5Tcopy(H5T_IEEE_F32LE);
      case 1:
        return H5Tcopy(H5T_STD_I8LE);
      case 2:
        return H5Tcopy(H5T_STD_U64BE);
      case 3: {
        hid_t t = H5Tcopy(H5T_C_S1);
        H5Tset_size(t, 6);
        return t;
      }
      case 4: {
        hid_t t = H5Tcopy(H5T_C_S1);
        H5Tset_size(t, H5T_VARIABLE);
        return t;
      }
      case 5: {
        hid_t t = H5Tcreate(H5T_COMPOUND, 16);
        H5Tinsert(t, "a", 0, H5T_NATIVE_DOUBLE);
        H5Tinsert(t, "b", 8, H5T_NATIVE_INT64);
        return t;
      }
      case 6: {
        const hsize_t two = 2;
        return H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, &two);
      }
      case 7:
        return H5Tcreate(H5T_OPAQUE, 4);
      default:
        return H5Tvlen_create(H5T_NATIVE_DOUBLE);
    }
  }

  // Writes one dataset, well formed or mutated. `dims` is the right shape.
  void dataset(const char* path, Elem elem, std::vector<std::size_t> dims, const Values& values,
               const char* unit) {
    enum {
      kNormal,
      kAbsent,
      kWrongType,
      kWrongRank,
      kWrongDims,
      kHuge,
      kGroup,
      kBadValues,
      kScalar
    };
    const int mutation = pick(9);
    if (mutation == kAbsent) return;
    if (mutation == kGroup) {
      group(path);
      return;
    }
    if (mutation == kWrongRank) {
      dims.resize(std::size_t(pick(5)));
      for (std::size_t& d : dims) d = pickOf<std::size_t>({2, 1, 3, n_, frames_});
    } else if (mutation == kWrongDims && !dims.empty()) {
      std::size_t& d = dims[std::size_t(pick(int(dims.size())))];
      d = pickOf<std::size_t>({d + 1, d > 0 ? d - 1 : 0, 0, 2 * d + 1, 1});
    } else if (mutation == kScalar) {
      dims.clear();
    }
    bool huge = false;
    std::vector<hsize_t> h(dims.begin(), dims.end());
    if (mutation == kHuge) {
      if (h.empty()) h.push_back(1);
      h[std::size_t(pick(int(h.size())))] =
          pickOf<hsize_t>({hsize_t(1) << 31, hsize_t(1) << 40, hsize_t(1) << 62,
                           (hsize_t(1) << 32) + 3, hsize_t(3'000'000'000)});
      huge = true;
    }
    const bool chunked = huge || (!h.empty() && pick(2) == 1);
    hid_t file_type = -1;
    if (mutation == kWrongType) {
      file_type = wrongType();
    } else {
      file_type = H5Tcopy(elem == kF64   ? H5T_NATIVE_DOUBLE
                          : elem == kI32 ? H5T_NATIVE_INT32
                                         : H5T_NATIVE_INT64);
    }
    std::vector<hsize_t> max_dims(h.size(), H5S_UNLIMITED);
    hid_t space =
        h.empty() ? H5Screate(H5S_SCALAR)
                  : H5Screate_simple(int(h.size()), h.data(), chunked ? max_dims.data() : nullptr);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (chunked) {
      std::vector<hsize_t> chunk(h.size(), 1);
      for (std::size_t k = 0; k < h.size(); ++k)
        chunk[k] = std::max<hsize_t>(1, std::min<hsize_t>(h[k], 4));
      H5Pset_chunk(dcpl, int(chunk.size()), chunk.data());
    }
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t set = H5Dcreate2(file_, path, file_type, space, lcpl, dcpl, H5P_DEFAULT);
    H5Pclose(lcpl);
    H5Pclose(dcpl);
    if (set >= 0 && !huge) {
      std::size_t count = 1;
      for (hsize_t d : h) count *= std::size_t(d);
      std::vector<double> v(count);
      for (std::size_t i = 0; i < count; ++i) v[i] = values(i);
      if (mutation == kBadValues && count > 0) {
        for (int k = 0, bad = 1 + pick(3); k < bad; ++k) {
          v[std::size_t(pick(int(count)))] = pickOf<double>(
              {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
               -1.0, 0.0, -1e308, 1e308, -std::numeric_limits<double>::infinity(), 4e9, -3e9});
        }
      }
      writeValues(set, file_type, v);
    }
    if (set >= 0) {
      if (unit != nullptr && unit[0] != '\0') attribute(set, "unit", unit);
      H5Dclose(set);
    }
    H5Sclose(space);
    H5Tclose(file_type);
  }

  void writeValues(hid_t set, hid_t file_type, const std::vector<double>& v) {
    if (v.empty()) return;
    const H5T_class_t cls = H5Tget_class(file_type);
    if (cls == H5T_FLOAT) {
      H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    } else if (cls == H5T_INTEGER) {
      std::vector<std::int64_t> ints(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double x = v[i];
        ints[i] = !(x == x)    ? std::numeric_limits<std::int64_t>::min()
                  : x >= 9e18  ? std::numeric_limits<std::int64_t>::max()
                  : x <= -9e18 ? std::numeric_limits<std::int64_t>::min()
                               : static_cast<std::int64_t>(x);
      }
      H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ints.data());
    } else if (cls == H5T_STRING && H5Tis_variable_str(file_type) > 0) {
      std::vector<const char*> texts(v.size(), "2.5");
      H5Dwrite(set, file_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data());
    } else if (cls == H5T_VLEN) {
      std::vector<hvl_t> seqs(v.size(), hvl_t{0, nullptr});
      H5Dwrite(set, file_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, seqs.data());
    } else {
      std::vector<unsigned char> bytes(v.size() * H5Tget_size(file_type), 0x41);
      H5Dwrite(set, file_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    }
  }

  // step, time and value of one H5MD time series with `count` samples of `shape`.
  void series(const std::string& group_path, std::size_t count, std::vector<std::size_t> shape,
              const Values& values, const char* unit) {
    if (pick(12) == 11) return;  // the whole group absent
    group(group_path.c_str());
    const int time_kind = pick(4);  // increasing, decreasing, constant, NaN
    const int step_kind = pick(3);  // increasing, repeating, negative
    dataset((group_path + "/step").c_str(), kI64, {count},
            [step_kind](std::size_t i) {
              return step_kind == 0 ? 100.0 * double(i) : step_kind == 1 ? 5.0 : -1.0 - double(i);
            },
            "");
    dataset((group_path + "/time").c_str(), kF64, {count},
            [time_kind](std::size_t i) {
              return time_kind == 0   ? 0.1 * double(i)
                     : time_kind == 1 ? 10.0 - double(i)
                     : time_kind == 2 ? 1.0
                                      : std::nan("");
            },
            "s");
    std::vector<std::size_t> dims{count};
    dims.insert(dims.end(), shape.begin(), shape.end());
    dataset((group_path + "/value").c_str(), kF64, dims, values, unit);
  }

  void particles(const std::string& root) {
    group(root.c_str());
    const std::size_t n = n_, f = frames_, d = dim_;
    const auto pos = [d](std::size_t i) {
      const std::size_t p = (i / d) % 1000, k = i % d;
      return k == 0 ? 2.0 + 2.1 * double(p % 7) : 1.0 + 2.1 * double(p / 7);
    };
    series(root + "/position", f, {n, d}, pos, "cm");
    series(
        root + "/velocity", f, {n, d}, [](std::size_t i) { return 0.5 * double(i % 5); }, "cm s-1");
    series(
        root + "/angle", f, {n}, [](std::size_t i) { return 0.1 * double(i); }, "rad");
    series(
        root + "/omega", f, {n}, [](std::size_t) { return 0.0; }, "rad s-1");
    if (pick(2) == 0)
      series(
          root + "/force", f, {n, d}, [](std::size_t) { return 1.0; }, "dyn");
    dataset((root + "/radius").c_str(), kF64, {n},
            [](std::size_t i) { return 0.85 + 0.05 * double(i % 6); }, "cm");
    dataset((root + "/mass").c_str(), kF64, {n}, [](std::size_t) { return 4.5; }, "g");
    const int species_kind = pick(4);  // grains + intruder + wall, all grains, unknown, all walls
    dataset((root + "/species").c_str(), kI32, {n},
            [n, species_kind](std::size_t i) {
              if (species_kind == 1) return 0.0;
              if (species_kind == 2) return 7.0;
              if (species_kind == 3) return 2.0;
              return i + 1 == n ? 2.0 : i + 2 == n ? 1.0 : 0.0;
            },
            "");
    dataset((root + "/id").c_str(), kI64, {n}, [](std::size_t i) { return double(i); }, "");
    group((root + "/box").c_str());
    dataset((root + "/box/edges").c_str(), kF64, {d},
            [](std::size_t i) { return i == 0 ? 16.0 : 30.0; }, "cm");
  }

  void observables() {
    const std::size_t f = frames_ + std::size_t(pick(2)), m = samples_;
    series(
        "/observables/box_offset", f, {}, [](std::size_t i) { return std::sin(double(i)); }, "cm");
    series(
        "/observables/box_velocity", f, {}, [](std::size_t i) { return std::cos(double(i)); },
        "cm s-1");
    series(
        "/observables/drive_phase", f, {},
        [](std::size_t i) { return 2.0 * M_PI * double(i) / 2.0; }, "rad");
    series(
        "/observables/drive_frequency", f, {}, [](std::size_t) { return 2.8; }, "Hz");
    if (pick(2) == 0) {
      series(
          "/observables/intruder_position", m, {2},
          [](std::size_t i) { return 8.0 + 0.1 * double(i); }, "cm");
      series(
          "/observables/intruder_velocity", m, {2}, [](std::size_t) { return 0.1; }, "cm s-1");
    }
    series(
        "/observables/kinetic_energy", m, {2}, [](std::size_t) { return 1.0; }, "erg");
    series(
        "/observables/potential_energy", m, {2}, [](std::size_t) { return 1.0; }, "erg");
  }

  void scalarString(const char* path, const std::string& text) {
    const int how = pick(4);  // fixed scalar, variable scalar, fixed [3], absent
    if (how == 3) return;
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, how == 1 ? H5T_VARIABLE : text.size() + 1);
    const hsize_t three = 3;
    hid_t space = how == 2 ? H5Screate_simple(1, &three, nullptr) : H5Screate(H5S_SCALAR);
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t set = H5Dcreate2(file_, path, type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
    if (set >= 0) {
      if (how == 1) {
        const char* p = text.c_str();
        H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
      } else {
        std::string buffer((how == 2 ? 3 : 1) * (text.size() + 1), '\0');
        std::memcpy(buffer.data(), text.data(), text.size());
        H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data());
      }
      H5Dclose(set);
    }
    H5Sclose(space);
    H5Tclose(type);
  }

  void parameters() {
    group("/parameters");
    const int config_kind = pick(3);
    const std::string config = config_kind == 0
                                   ? "[grains]\ncount = 1\n[intruder]\nradius_cm = 2.0\n"
                               : config_kind == 1 ? in_.ConsumeRandomLengthString(200)
                                                  : std::string();
    scalarString("/parameters/config", config);
    scalarString("/parameters/build_flags", "Release fuzz");
    const auto scalar = [&](const char* path, Elem elem, double v) {
      dataset(
          path, elem, {}, [v](std::size_t) { return v; }, "");
    };
    scalar("/parameters/seed", kI64, pickOf<double>({1.0, -1.0, 0.0, 1e19}));
    scalar("/parameters/frames_per_period", kI64,
           pickOf<double>({2.0, 0.0, -3.0, 1.0, 5e9, 1e300}));
    scalar("/parameters/frame_interval_s", kF64, 0.1);
    scalar("/parameters/dt_s", kF64, pickOf<double>({5e-5, 0.0, -1.0, std::nan("")}));
  }

  FuzzedDataProvider& in_;
  hid_t file_ = -1;
  int layout_ = 0;
  std::size_t n_ = 0, frames_ = 0, samples_ = 0, dim_ = 2;
};

}  // namespace shakebox::fuzz
