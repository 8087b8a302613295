#pragma once
// Ownership of HDF5 identifiers, and the HDF5 error stack turned into exception text.
//
// The HDF5 C API (1.10) hands out integer identifiers that must each be closed with the close
// function of their kind. `Handle` owns one and closes it when it goes out of scope; `close()`
// closes it early and reports failure, which matters for files being written (a full disk shows
// up when the last buffers are flushed). `QuietErrors` stops the library printing its error stack
// to stderr for the duration of a read or write: the engine reports errors itself, as an
// exception whose message names the file and the object, plus the library's own most specific
// complaint (`error_detail`).
#include <hdf5.h>

#include <algorithm>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sph/core/errors.hpp"

namespace sph::io::h5 {

/// An owned HDF5 identifier (file, group, dataset, dataspace, datatype, attribute, property list).
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);

  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  explicit operator bool() const { return valid(); }

  /// Close now; returns false when the library reports a failure (the handle is released anyway).
  bool close() {
    if (!valid()) return true;
    const herr_t status = closer_(std::exchange(id_, H5I_INVALID_HID));
    return status >= 0;
  }

 private:
  void reset() {
    if (valid()) closer_(std::exchange(id_, H5I_INVALID_HID));
  }
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// The deepest (most specific) descriptions on the HDF5 error stack, e.g. "truncated file:
/// eof = 4096, sblock->base_addr = 0, stored_eof = 81920"; empty when the stack is empty.
/// Clears the stack.
inline std::string error_detail() {
  std::vector<std::string> descs;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* err, void* data) -> herr_t {
        if (err && err->desc && *err->desc) static_cast<std::vector<std::string>*>(data)->emplace_back(err->desc);
        return 0;
      },
      &descs);
  H5Eclear2(H5E_DEFAULT);
  if (descs.empty()) return {};
  std::string last = descs.back();
  // A failed system call is described over several lines with all its arguments ("file write
  // failed: time = ..., errno = 27, error message = 'File too large', buf = ..."): its reason is
  // what the message needs.
  if (const std::size_t k = last.find("error message = '"); k != std::string::npos) {
    const std::size_t from = k + 17, to = last.find('\'', from);
    last = last.substr(0, last.find(':')) + ": " + last.substr(from, to == std::string::npos ? to : to - from);
  }
  std::string out = last;
  if (descs.size() > 1 && descs.front() != descs.back()) out = descs.front() + ": " + out;
  std::replace(out.begin(), out.end(), '\n', ' ');
  return out;
}

/// An InputError whose text is "<file>: <object>: <problem> (HDF5: <detail>)"; object may be empty.
[[noreturn]] inline void fail(const std::string& file, const std::string& object, const std::string& problem) {
  const std::string detail = error_detail();
  std::string text = message("'", file, "'");
  if (!object.empty()) text += message(": ", object);
  text += message(": ", problem);
  if (!detail.empty()) text += message(" (HDF5: ", detail, ")");
  throw InputError(text);
}

/// Silence HDF5's automatic error printing in this scope; restores the previous handler after.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// ---- owning constructors: each checks the id and names the object on failure ---------------
inline Handle checked(hid_t id, Handle::Closer closer, const std::string& file, const std::string& object,
                      const char* what) {
  if (id < 0) fail(file, object, what);
  return Handle(id, closer);
}
inline Handle group_handle(hid_t id, const std::string& file, const std::string& object, const char* what) {
  return checked(id, H5Gclose, file, object, what);
}
inline Handle dataset_handle(hid_t id, const std::string& file, const std::string& object, const char* what) {
  return checked(id, H5Dclose, file, object, what);
}
inline Handle attribute_handle(hid_t id, const std::string& file, const std::string& object, const char* what) {
  return checked(id, H5Aclose, file, object, what);
}
inline Handle space_handle(hid_t id, const std::string& file, const std::string& object, const char* what) {
  return checked(id, H5Sclose, file, object, what);
}
inline Handle type_handle(hid_t id, const std::string& file, const std::string& object, const char* what) {
  return checked(id, H5Tclose, file, object, what);
}
inline Handle plist_handle(hid_t id, const std::string& file, const std::string& object, const char* what) {
  return checked(id, H5Pclose, file, object, what);
}
inline Handle file_handle(hid_t id, const std::string& file, const char* what) {
  return checked(id, H5Fclose, file, "", what);
}

/// The HDF5 memory type of a C++ arithmetic type.
template <class T>
hid_t native_type() {
  static_assert(std::is_arithmetic_v<T>, "native_type: arithmetic types only");
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, float>) return H5T_NATIVE_FLOAT;
  else if constexpr (std::is_same_v<T, long double>) return H5T_NATIVE_LDOUBLE;
  else if constexpr (std::is_same_v<T, bool>) return H5T_NATIVE_HBOOL;
  else if constexpr (std::is_same_v<T, signed char> || std::is_same_v<T, char>) return H5T_NATIVE_SCHAR;
  else if constexpr (std::is_same_v<T, unsigned char>) return H5T_NATIVE_UCHAR;
  else if constexpr (std::is_same_v<T, short>) return H5T_NATIVE_SHORT;
  else if constexpr (std::is_same_v<T, unsigned short>) return H5T_NATIVE_USHORT;
  else if constexpr (std::is_same_v<T, int>) return H5T_NATIVE_INT;
  else if constexpr (std::is_same_v<T, unsigned>) return H5T_NATIVE_UINT;
  else if constexpr (std::is_same_v<T, long>) return H5T_NATIVE_LONG;
  else if constexpr (std::is_same_v<T, unsigned long>) return H5T_NATIVE_ULONG;
  else if constexpr (std::is_same_v<T, long long>) return H5T_NATIVE_LLONG;
  else return H5T_NATIVE_ULLONG;
}

}  // namespace sph::io::h5
