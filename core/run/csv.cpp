#include "core/run/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace sightline {
namespace {

template <class F>
void for_each_value(const Sample& s, F&& f) {
  const State& x = s.x;
  const double v[] = {s.t,       x.p.x(),    x.p.y(),     x.p.z(),     x.v.x(),      x.v.y(),
                      x.v.z(),   x.q.w(),    x.q.x(),     x.q.y(),     x.q.z(),      x.omega.x(),
                      x.omega.y(), x.omega.z(), s.u.f,     s.u.tau.x(), s.u.tau.y(), s.u.tau.z(),
                      s.m.e_pt,  s.m.e_z,    s.m.mu_z,    s.m.mu_yaw,  s.m.mu_pitch, s.m.rho,
                      s.m.s3,    s.wind_estimate.x(), s.wind_estimate.y(), s.wind_estimate.z(),
                      s.rotor_thrust(0), s.rotor_thrust(1), s.rotor_thrust(2), s.rotor_thrust(3),
                      s.saturated ? 1.0 : 0.0};
  for (double d : v) f(d);
}

}  // namespace

bool row_is_finite(const Sample& s) {
  bool ok = true;
  for_each_value(s, [&](double d) { ok = ok && std::isfinite(d); });
  return ok;
}

void append_csv_row(std::string& out, const Sample& s) {
  bool first = true;
  for_each_value(s, [&](double d) {
    if (!first) out.push_back(',');
    first = false;
    fmt::format_to(std::back_inserter(out), "{:.17g}", d);
  });
  out.push_back('\n');
}

CsvWriter::CsvWriter(const std::string& path) : path_(path) {
  if (path == "-") {
    f_ = stdout;
  } else {
    f_ = std::fopen(path.c_str(), "w");
    owned_ = true;
    if (!f_) throw std::runtime_error(fmt::format("--csv: cannot open '{}': {}", path, std::strerror(errno)));
  }
  buf_.reserve(1 << 16);
  buf_.append(kCsvHeader);
  buf_.push_back('\n');
}

CsvWriter::~CsvWriter() {
  try {
    flush();
  } catch (...) {
  }
  if (owned_ && f_) std::fclose(f_);
}

void CsvWriter::write(const Sample& s) {
  append_csv_row(buf_, s);
  ++rows_;
  if (buf_.size() > (1 << 16)) flush();
}

void CsvWriter::flush() {
  if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
    throw std::runtime_error(fmt::format("--csv: write to '{}' failed: {}", path_, std::strerror(errno)));
  buf_.clear();
  if (std::fflush(f_) != 0)
    throw std::runtime_error(fmt::format("--csv: write to '{}' failed: {}", path_, std::strerror(errno)));
}

}  // namespace sightline
