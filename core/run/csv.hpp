// The CSV contract of DESIGN.md Sec. 3: fixed columns, SI units, %.17g, one row per logged
// step. Shared by sightline-sim and sightline-echo so that their files compare row by row.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

#include "core/run/sample.hpp"

namespace sightline {

inline constexpr std::string_view kCsvHeader =
    "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,f,tau1,tau2,tau3,e_pt,e_z,mu_z,mu_yaw,mu_pitch,rho,s3,"
    "wind_est_x,wind_est_y,wind_est_z,rotor1,rotor2,rotor3,rotor4,saturated";

// True when every value a row would hold is finite (rows with NaN/Inf are never written).
bool row_is_finite(const Sample& s);

// Appends one row (with the trailing newline) to `out`.
void append_csv_row(std::string& out, const Sample& s);

// Buffered writer for a path or "-" (stdout). Throws std::runtime_error on I/O failure.
class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void write(const Sample& s);
  void flush();
  std::uint64_t rows() const { return rows_; }

 private:
  std::FILE* f_ = nullptr;
  bool owned_ = false;
  std::string path_;
  std::string buf_;
  std::uint64_t rows_ = 0;
};

}  // namespace sightline
