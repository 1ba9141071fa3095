#include "app/gui/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "app/gui/gl.hpp"
#include "sightline/gui/shaders.hpp"

namespace sightline::gui {

namespace {

constexpr float kPi = 3.14159265358979f;
using Vertex = SceneRenderer::Vertex;

struct Rgba {
  float r, g, b, a;
};
Rgba rgb(const float c[3], float a = 1.0f) { return {c[0], c[1], c[2], a}; }
Rgba shade(Rgba c, float k) { return {c.r * k, c.g * k, c.b * k, c.a}; }

void put(std::vector<Vertex>& out, const Vec3f& p, Rgba c) { out.push_back({p.x(), p.y(), p.z(), c.r, c.g, c.b, c.a}); }

void line(std::vector<Vertex>& out, const Vec3f& a, const Vec3f& b, Rgba c) {
  put(out, a, c);
  put(out, b, c);
}

void tri(std::vector<Vertex>& out, const Vec3f& a, const Vec3f& b, const Vec3f& c, Rgba col) {
  put(out, a, col);
  put(out, b, col);
  put(out, c, col);
}

void quad(std::vector<Vertex>& out, const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d, Rgba col) {
  tri(out, a, b, c, col);
  tri(out, a, c, d, col);
}

// Where the eye is, and how many metres one pixel spans at unit distance.
struct Eye {
  Vec3f pos;
  float metres_per_pixel;
};

// A flat band of `width` m (at least `min_px` pixels) from a to b that faces the eye: a thick
// line in any GL profile.
void ribbon(std::vector<Vertex>& out, const Eye& eye_, const Vec3f& a, const Vec3f& b, float width,
            Rgba ca, Rgba cb, float min_px = 1.6f) {
  const Vec3f& eye = eye_.pos;
  width = std::max(width, min_px * eye_.metres_per_pixel * (0.5f * (a + b) - eye).norm());
  const Vec3f dir = b - a;
  Vec3f side = dir.cross(eye - 0.5f * (a + b));
  if (side.norm() < 1e-9f) return;
  side = side.normalized() * (0.5f * width);
  const Vec3f p0 = a - side, p1 = a + side, p2 = b + side, p3 = b - side;
  put(out, p0, ca);
  put(out, p1, ca);
  put(out, p2, cb);
  put(out, p0, ca);
  put(out, p2, cb);
  put(out, p3, cb);
}

// Lambert-ish shading with a fixed light from above, so the model reads as 3D.
float lighting(const Vec3f& normal) {
  static const Vec3f light = Vec3f(0.35f, -0.45f, 0.82f).normalized();
  return 0.50f + 0.50f * std::max(0.0f, normal.normalized().dot(light));
}

// Box with half extents h, centred at c, axes given by the columns of R (body -> world).
void box(std::vector<Vertex>& out, const Eigen::Matrix3f& R, const Vec3f& c, const Vec3f& h, Rgba col) {
  const Vec3f ax[3] = {R.col(0) * h.x(), R.col(1) * h.y(), R.col(2) * h.z()};
  for (int i = 0; i < 3; ++i) {
    const Vec3f u = ax[(i + 1) % 3], v = ax[(i + 2) % 3];
    for (int s = -1; s <= 1; s += 2) {
      const Vec3f n = float(s) * ax[i];
      const Vec3f fc = c + n;
      const Rgba k = shade(col, lighting(n));
      if (s > 0)
        quad(out, fc - u - v, fc + u - v, fc + u + v, fc - u + v, k);
      else
        quad(out, fc - u - v, fc - u + v, fc + u + v, fc + u - v, k);
    }
  }
}

void disc(std::vector<Vertex>& out, const Vec3f& c, const Vec3f& u, const Vec3f& v, float r, Rgba col, int n = 24) {
  for (int i = 0; i < n; ++i) {
    const float a0 = 2 * kPi * float(i) / float(n), a1 = 2 * kPi * float(i + 1) / float(n);
    tri(out, c, c + r * (std::cos(a0) * u + std::sin(a0) * v), c + r * (std::cos(a1) * u + std::sin(a1) * v), col);
  }
}

std::uint32_t compile(GLenum kind, const char* src, const char* name) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader ") + name + ": " + log);
  }
  return s;
}

}  // namespace

SceneRenderer::SceneRenderer() {
  const GLuint vs = compile(GL_VERTEX_SHADER, shaders::scene_vert, "scene.vert.glsl");
  const GLuint fs = compile(GL_FRAGMENT_SHADER, shaders::scene_frag, "scene.frag.glsl");
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program_, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader program: ") + log);
  }
  loc_vp_ = glGetUniformLocation(program_, "u_view_projection");
  loc_fog_color_ = glGetUniformLocation(program_, "u_fog_color");
  loc_fog_near_ = glGetUniformLocation(program_, "u_fog_near");
  loc_fog_far_ = glGetUniformLocation(program_, "u_fog_far");
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
}

SceneRenderer::~SceneRenderer() {
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void SceneRenderer::upload_and_draw(const std::vector<Vertex>& v, unsigned mode) {
  if (v.empty()) return;
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(Vertex)), v.data(), GL_STREAM_DRAW);
  glDrawArrays(mode, 0, GLsizei(v.size()));
  vertex_count_ += v.size();
}

void SceneRenderer::quadrotor(const State& x, bool muted) {
  const Vec3f p = x.p.cast<float>();
  const Eigen::Matrix3f R = x.q.normalized().toRotationMatrix().cast<float>();
  const Vec3f b1 = R.col(0), b2 = R.col(1), b3 = R.col(2);
  const float dim = muted ? 0.6f : 1.0f;
  const auto grey = [&](float r, float g, float b, float a = 1) { return Rgba{dim * r, dim * g, dim * b, a}; };
  box(solid_, R, p, Vec3f(0.045f, 0.045f, 0.018f), grey(0.62f, 0.64f, 0.70f));
  for (int k = 0; k < 4; ++k) {
    const float ang = kPi / 4 + float(k) * kPi / 2;
    const Vec3f dir = std::cos(ang) * b1 + std::sin(ang) * b2;
    Eigen::Matrix3f Ra;
    Ra.col(0) = dir;
    Ra.col(1) = b3.cross(dir);
    Ra.col(2) = b3;
    box(solid_, Ra, p + 0.5f * kArmLength * dir, Vec3f(0.5f * kArmLength, 0.007f, 0.006f), grey(0.45f, 0.47f, 0.52f));
    const Vec3f tip = p + kArmLength * dir;
    box(solid_, Ra, tip + 0.012f * b3, Vec3f(0.012f, 0.012f, 0.014f), grey(0.30f, 0.31f, 0.35f));
    const Rgba rotor = k < 2 ? grey(0.85f, 0.88f, 0.95f, 0.35f) : grey(0.95f, 0.75f, 0.55f, 0.35f);
    disc(translucent_, tip + 0.028f * b3, b1, b2, 0.062f, rotor);
  }
}

void SceneRenderer::draw(const SceneInput& s, const OrbitCamera& camera, const Viewport& vp, int fb_height) {
  viewport_ = vp;
  view_projection_ = camera.view_projection(vp.aspect());
  const Eye eye{camera.eye(), 2.0f * std::tan(0.5f * camera.fov_deg * kPi / 180.0f) / float(std::max(vp.height, 1))};
  lines_.clear();
  solid_.clear();
  translucent_.clear();
  vertex_count_ = 0;

  const Vec3f target = s.target.cast<float>();
  const float z0 = float(s.altitude);
  const float r = float(std::max(s.arc_radius, 0.05));
  const Vec3f p = s.vehicle.p.cast<float>();

  // Ground grid at z = 0: minor lines every 0.25 m, major every 1 m, fading with distance.
  const float extent = std::max(2.0f, std::ceil(2.0f * r));
  for (int i = -int(extent * 4); i <= int(extent * 4); ++i) {
    const float c = float(i) * 0.25f;
    const bool major = i % 4 == 0;
    const Rgba col = major ? Rgba{0.34f, 0.37f, 0.44f, 1} : Rgba{0.20f, 0.22f, 0.27f, 1};
    line(lines_, Vec3f(target.x() + c, target.y() - extent, 0), Vec3f(target.x() + c, target.y() + extent, 0), col);
    line(lines_, Vec3f(target.x() - extent, target.y() + c, 0), Vec3f(target.x() + extent, target.y() + c, 0), col);
  }

  // Target marker: an octahedron with a post down to the ground.
  {
    const float a = 0.06f;
    const Vec3f e[6] = {Vec3f(a, 0, 0), Vec3f(-a, 0, 0), Vec3f(0, a, 0), Vec3f(0, -a, 0), Vec3f(0, 0, a), Vec3f(0, 0, -a)};
    const int faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (const auto& f : faces) {
      const Vec3f n = (e[f[1]] - e[f[0]]).cross(e[f[2]] - e[f[0]]);
      tri(solid_, target + e[f[0]], target + e[f[1]], target + e[f[2]], shade(rgb(colors::target), lighting(n)));
    }
    if (std::abs(target.z()) > 1e-3f)
      line(lines_, Vec3f(target.x(), target.y(), 0), target, rgb(colors::target, 0.6f));
    // The arc's axis: from the target up to the altitude plane.
    line(lines_, target, Vec3f(target.x(), target.y(), z0), rgb(colors::target, 0.55f));
    for (int i = 0; i < 32; ++i) {  // a ring on the ground around the target
      const float a0 = 2 * kPi * float(i) / 32, a1 = 2 * kPi * float(i + 1) / 32;
      line(lines_, Vec3f(target.x() + 0.1f * std::cos(a0), target.y() + 0.1f * std::sin(a0), 0),
           Vec3f(target.x() + 0.1f * std::cos(a1), target.y() + 0.1f * std::sin(a1), 0), rgb(colors::target, 0.8f));
    }
  }

  // Line-of-sight orbit arc at z0 about the target, and the vehicle's drop line to the ground.
  const int arc_n = 128;
  for (int i = 0; i < arc_n; ++i) {
    const float a0 = 2 * kPi * float(i) / arc_n, a1 = 2 * kPi * float(i + 1) / arc_n;
    const Vec3f q0(target.x() + r * std::cos(a0), target.y() + r * std::sin(a0), z0);
    const Vec3f q1(target.x() + r * std::cos(a1), target.y() + r * std::sin(a1), z0);
    ribbon(solid_, eye, q0, q1, 0.010f * std::max(1.0f, r), rgb(colors::arc), rgb(colors::arc), 2.0f);
  }
  line(lines_, Vec3f(p.x(), p.y(), 0), p, Rgba{0.55f, 0.58f, 0.65f, 1});

  // Quadrotor: body, four arms in an X, motors and translucent rotor discs; then b1, b2, b3.
  quadrotor(s.vehicle, false);
  const Eigen::Matrix3f R = s.vehicle.q.normalized().toRotationMatrix().cast<float>();
  const Vec3f b1 = R.col(0), b2 = R.col(1), b3 = R.col(2);
  // Line of sight to the target, green on target through yellow to orange at e_pt >= 0.5.
  {
    const std::array<float, 4> rgba = colors::pointing_error(s.pointing_error);
    const Rgba c{rgba[0], rgba[1], rgba[2], rgba[3]};
    const Vec3f los = target - p;
    const float len = los.norm();
    // Starts where b1 ends, so that b1 on target reads as one red-then-coloured line.
    if (len > kAxisLength) ribbon(solid_, eye, p + (kAxisLength / len) * los, target, 0.008f, c, c);
  }

  const float aw = 0.018f;
  ribbon(solid_, eye, p, p + kAxisLength * b1, aw, rgb(colors::b1), rgb(colors::b1), 3.0f);
  ribbon(solid_, eye, p, p + kAxisLength * b2, aw, rgb(colors::b2), rgb(colors::b2), 3.0f);
  ribbon(solid_, eye, p, p + kAxisLength * b3, aw, rgb(colors::b3), rgb(colors::b3), 3.0f);

  // Flown trail, fading towards its oldest point.
  const std::size_t n = s.trail.size();
  for (std::size_t i = 1; i < n; ++i) {
    if (i < s.trail_breaks.size() && s.trail_breaks[i]) continue;  // samples missing: a hole, not a chord
    const float a0 = 0.95f * float(i - 1) / float(n), a1 = 0.95f * float(i) / float(n);
    ribbon(translucent_, eye, s.trail[i - 1], s.trail[i], 0.010f, rgb(colors::trail, a0), rgb(colors::trail, a1), 2.0f);
  }

  // What the law sees (noise, delay): a muted body with its b1, beside the truth.
  if (s.ghost) {
    quadrotor(*s.ghost, true);
    const Vec3f g = s.ghost->p.cast<float>();
    const Vec3f gb1 = s.ghost->q.normalized().toRotationMatrix().col(0).cast<float>();
    ribbon(solid_, eye, g, g + kAxisLength * gb1, 0.6f * aw, rgb(colors::b1, 0.5f), rgb(colors::b1, 0.5f), 2.0f);
  }

  // The other vehicles on the domain: muted bodies, b1 only, their own trails.
  for (const OtherVehicle& o : s.others) {
    quadrotor(o.x, true);
    const Vec3f q = o.x.p.cast<float>();
    const Vec3f ob1 = o.x.q.normalized().toRotationMatrix().col(0).cast<float>();
    ribbon(solid_, eye, q, q + kAxisLength * ob1, 0.6f * aw, rgb(colors::b1, 0.7f), rgb(colors::b1, 0.7f), 2.0f);
    const std::size_t m = o.trail.size();
    for (std::size_t i = 1; i < m; ++i) {
      if (i < o.breaks.size() && o.breaks[i]) continue;
      const float a0 = 0.8f * float(i - 1) / float(m), a1 = 0.8f * float(i) / float(m);
      ribbon(translucent_, eye, o.trail[i - 1], o.trail[i], 0.008f, rgb(colors::other_trail, a0),
             rgb(colors::other_trail, a1), 2.0f);
    }
  }

  // Altitude plane z = z0 (translucent) with a faint outline.
  {
    const float h = std::max(1.45f * r, 0.8f);
    const Vec3f c(target.x(), target.y(), z0);
    const Vec3f q[4] = {c + Vec3f(-h, -h, 0), c + Vec3f(h, -h, 0), c + Vec3f(h, h, 0), c + Vec3f(-h, h, 0)};
    quad(translucent_, q[0], q[1], q[2], q[3], Rgba{colors::plane[0], colors::plane[1], colors::plane[2], colors::plane[3]});
    for (int i = 0; i < 4; ++i) line(lines_, q[i], q[(i + 1) % 4], Rgba{0.35f, 0.60f, 1.0f, 0.45f});
  }

  // Draw: opaque first (depth written), then translucent (depth tested, not written).
  glViewport(vp.x, fb_height - vp.y - vp.height, vp.width, vp.height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, fb_height - vp.y - vp.height, vp.width, vp.height);
  glClearColor(colors::background[0], colors::background[1], colors::background[2], 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(program_);
  glUniformMatrix4fv(loc_vp_, 1, GL_FALSE, view_projection_.data());
  glUniform3f(loc_fog_color_, colors::background[0], colors::background[1], colors::background[2]);
  glUniform1f(loc_fog_near_, camera.distance * 1.2f);
  glUniform1f(loc_fog_far_, camera.distance * 3.5f + 4.0f);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glDepthMask(GL_TRUE);
  upload_and_draw(lines_, GL_LINES);
  upload_and_draw(solid_, GL_TRIANGLES);
  glDepthMask(GL_FALSE);
  upload_and_draw(translucent_, GL_TRIANGLES);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
}

}  // namespace sightline::gui
