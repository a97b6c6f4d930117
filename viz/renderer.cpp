#include "viz/renderer.hpp"
#include "errors/errors.hpp"

#include "viz/plot.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <plplot.h>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace flexgrip::viz {

namespace {

const char* vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in float value;
uniform mat4 transform;
uniform mat3 rotation;  // the view rotation alone: normals must not see the projection's scaling
out vec3 n;
out float t;
void main() {
  gl_Position = transform * vec4(position, 1.0);
  n = normalize(rotation * normal);
  t = value;
}
)";

const char* fragment_shader = R"(#version 330 core
in vec3 n;
in float t;
uniform sampler2D colours;
uniform int mode;       // 0: colour map, 1: flat colour, 2: unlit flat colour (lines)
uniform int lit;
uniform vec4 flat_colour;
out vec4 colour;
void main() {
  vec3 base = mode == 0 ? texture(colours, vec2(clamp(t, 0.0, 1.0), 0.5)).rgb : flat_colour.rgb;
  vec3 nn = normalize(n);
  if (!gl_FrontFacing) nn = -nn;
  // flat colours: a key light from the upper left, for the shapes; a field: a headlight that
  // leaves a face turned to the viewer its exact colour-map colour and darkens others a little,
  // alike on both sides of the view (mirror-image hinges read the same strain)
  vec3 light = normalize(vec3(-0.35, 0.45, 1.0));
  float diffuse = max(dot(nn, light), 0.0);
  float shade = (mode == 2 || lit == 0) ? 1.0 : mode == 0 ? 0.8 + 0.2 * abs(nn.z) : 0.38 + 0.62 * diffuse;
  colour = vec4(base * shade, flat_colour.a);
}
)";

GLuint compile(GLenum kind, const char* source) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("render: shader: ") + log);
  }
  return s;
}

/// Triangles as separate vertices with flat normals: (position, normal, value) per vertex.
std::vector<float> triangle_soup(const SurfaceMesh& m, bool use_field, const std::array<double, 2>& range) {
  std::vector<float> out;
  out.reserve(m.triangles.size() * 21);
  const double span = range[1] > range[0] ? range[1] - range[0] : 1.0;
  for (const auto& t : m.triangles) {
    Eigen::Vector3f p[3];
    for (int k = 0; k < 3; ++k) p[k] = Eigen::Vector3f(m.positions[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])].data());
    Eigen::Vector3f n = (p[1] - p[0]).cross(p[2] - p[0]);
    if (n.norm() > 0) n.normalize();
    for (int k = 0; k < 3; ++k) {
      const int v = t[static_cast<std::size_t>(k)];
      const float value = use_field ? static_cast<float>((m.field[static_cast<std::size_t>(v)] - range[0]) / span) : 0.5f;
      out.insert(out.end(), {p[k].x(), p[k].y(), p[k].z(), n.x(), n.y(), n.z(), value});
    }
  }
  return out;
}

Eigen::Matrix3f view_rotation(CameraPreset c) {
  if (c == CameraPreset::axis) return Eigen::Matrix3f::Identity();
  // look from (1, −1, 1) (or the oblique (0.3, 0.25, 1)) toward the origin, y of the part kept upward on screen
  const Eigen::Vector3f eye =
      (c == CameraPreset::oblique ? Eigen::Vector3f(0.3f, 0.25f, 1.0f) : Eigen::Vector3f(1.0f, -1.0f, 1.0f)).normalized();
  Eigen::Vector3f up(0.0f, 1.0f, 0.0f);
  const Eigen::Vector3f right = up.cross(eye).normalized();
  up = eye.cross(right);
  Eigen::Matrix3f r;
  r.row(0) = right;
  r.row(1) = up;
  r.row(2) = eye;
  return r;
}

/// Title, colour bar ticks and label, scale bar and scene labels over the rendered image.
/// `project` maps a scene point to image fractions (x right, y up); `per_length` is the image
/// width fraction of one length unit in the view plane.
void label_image(Image& image, const RenderOptions& o, const std::array<double, 2>& range, double bar_x1, double bar_y0, double bar_y1,
                 const std::function<Eigen::Vector2d(const std::array<float, 3>&)>& project, double per_length) {
  plplot_draw(image, [&] {
    pladv(0);
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plscol0(15, 20, 20, 20);
    plcol0(15);
    plschr(0.0, 0.9);  // PLplot's character height follows the page: a fixed share of the image
    if (!o.title.empty()) plptex(0.04, 0.95, 1.0, 0.0, 0.0, o.title.c_str());
    if (o.colour_bar) {
      plschr(0.0, 0.75);
      for (int k = 0; k <= 4; ++k) {
        const double f = k / 4.0;
        const double value = range[0] + f * (range[1] - range[0]);
        const double y = bar_y0 + f * (bar_y1 - bar_y0);
        plptex(bar_x1 + 0.008, y - 0.008, 1.0, 0.0, 0.0, fmt::format("{:.4g}", value).c_str());
        pljoin(bar_x1, y, bar_x1 + 0.005, y);
      }
      const std::string label = o.field_unit.empty() ? o.field_label : o.field_label + " [" + o.field_unit + "]";
      plptex(0.985, bar_y1 + 0.05, 1.0, 0.0, 1.0, label.c_str());  // right-aligned inside the image
    }
    plschr(0.0, 0.75);
    if (o.scale_bar && per_length > 0.0) {
      const double length = round_length(0.15 / per_length), w = length * per_length;
      const double x0 = 0.05, y0 = 0.06, tick = 0.012 * image.width / image.height;
      plwidth(2.0 * image.height / 1200.0);
      pljoin(x0, y0, x0 + w, y0);
      pljoin(x0, y0 - tick, x0, y0 + tick);
      pljoin(x0 + w, y0 - tick, x0 + w, y0 + tick);
      plptex(x0 + 0.5 * w, y0 + 1.6 * tick, 1.0, 0.0, 0.5, fmt::format("{:g} {}", length, o.length_unit).c_str());
      plwidth(1.0);
    }
    for (const auto& l : o.labels) {
      const Eigen::Vector2d at = project(l.at);
      plptex(at.x(), at.y(), 1.0, 0.0, 0.5, l.text.c_str());
    }
  });
}

}  // namespace

namespace {

/// A mesh as one render draws it: in `colour` unless its field is used, its edges drawn or not
/// (a ghost is a mesh drawn flat and translucent without being copied).
struct Drawn {
  const SurfaceMesh* mesh;
  std::array<float, 4> colour;
  bool use_field = true, use_edges = true;
  [[nodiscard]] bool field() const { return use_field && !mesh->field.empty(); }
};

std::vector<Drawn> as_drawn(const std::vector<SurfaceMesh>& meshes) {
  std::vector<Drawn> out;
  for (const auto& m : meshes) out.push_back({&m, m.colour});
  return out;
}

std::array<double, 2> range_of(const std::vector<Drawn>& items, const RenderOptions& o) {
  double lo = o.field_min, hi = o.field_max, mn = 1e300, mx = -1e300;
  for (const auto& d : items)
    if (d.field())
      for (float v : d.mesh->field) mn = std::min(mn, static_cast<double>(v)), mx = std::max(mx, static_cast<double>(v));
  if (mn <= mx) {
    if (std::isnan(lo)) lo = mn;
    if (std::isnan(hi)) hi = mx;
  }
  if (std::isnan(lo)) lo = 0.0;
  if (std::isnan(hi)) hi = 1.0;
  if (!(hi > lo)) hi = lo + (lo == 0.0 ? 1.0 : std::abs(lo) * 1e-6);
  return {lo, hi};
}

Image render(const std::vector<Drawn>& items, const RenderOptions& o);

}  // namespace

std::array<double, 2> field_range(const std::vector<SurfaceMesh>& meshes, const RenderOptions& o) { return range_of(as_drawn(meshes), o); }

std::array<double, 2> field_range(const SurfaceMesh& mesh, const RenderOptions& o) { return range_of({{&mesh, mesh.colour}}, o); }

double round_length(double target) {
  if (!(target > 0.0) || !std::isfinite(target)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  for (double f : {5.0, 2.0, 1.0})
    if (f * decade <= target) return f * decade;
  return decade;
}

Image render_surface(const SurfaceMesh& mesh, const RenderOptions& o, const SurfaceMesh* ghost) {
  std::vector<Drawn> items{{&mesh, mesh.colour}};
  if (ghost) items.push_back({ghost, {0.55f, 0.55f, 0.58f, 0.28f}, false, false});
  return render(items, o);
}

Image render_scene(const std::vector<SurfaceMesh>& meshes, const RenderOptions& o) { return render(as_drawn(meshes), o); }

namespace {

Image render(const std::vector<Drawn>& items, const RenderOptions& o) {
  if (o.width < 16 || o.width > 8192 || o.height < 16 || o.height > 8192)
    throw flexgrip::InputError(fmt::format("render: image {}x{} is not valid; expected 16..8192 pixels each way", o.width, o.height));
  bool any_field = false;
  for (const auto& d : items) {
    const SurfaceMesh& mesh = *d.mesh;
    if (!mesh.field.empty() && mesh.field.size() != mesh.positions.size())
      throw flexgrip::InputError("render: the field has " + std::to_string(mesh.field.size()) + " values for " +
                                 std::to_string(mesh.positions.size()) + " vertices");
    any_field = any_field || d.field();
    for (const auto& t : mesh.triangles)
      for (int v : t)
        if (v < 0 || v >= static_cast<int>(mesh.positions.size()))
          throw flexgrip::InputError("render: a triangle refers to a missing vertex");
    for (const auto& e : mesh.edges)
      for (int v : e)
        if (v < 0 || v >= static_cast<int>(mesh.positions.size())) throw flexgrip::InputError("render: an edge refers to a missing vertex");
  }
  const bool colour_bar = o.colour_bar && any_field;
  const int ss = std::clamp(o.supersampling, 1, 4);
  const int W = o.width * ss, H = o.height * ss;

  // framing: orthographic, the part fitted into the left 80 % of the image (the colour bar right)
  const Eigen::Matrix3f R = view_rotation(o.camera);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  for (const auto& d : items)
    for (const auto& p : d.mesh->positions) {
      const Eigen::Vector3f q = R * Eigen::Vector3f(p.data());
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  if (lo.x() > hi.x()) lo = hi = Eigen::Vector3f::Zero();
  const Eigen::Vector3f centre = 0.5f * (lo + hi), size = (hi - lo).cwiseMax(1e-9f);
  const float area_w = colour_bar ? 0.78f : 0.94f, area_h = 0.86f;
  const float aspect = static_cast<float>(W) / static_cast<float>(H);
  // NDC x per length; NDC y per length is aspect times it, so that a pixel is square (a circle
  // stays round on a wide image)
  const float scale = std::min(2.0f * area_w / size.x(), 2.0f * area_h / (aspect * size.y()));
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.block<3, 1>(0, 3) = -R * centre;
  Eigen::Matrix4f P = Eigen::Matrix4f::Identity();
  P(0, 0) = scale;
  P(1, 1) = scale * aspect;
  P(2, 2) = -1.0f / std::max(size.z(), 1e-9f);
  P(0, 3) = colour_bar ? area_w - 1.0f + 0.02f : 0.0f;  // centre of the part's area in NDC x
  const Eigen::Matrix4f transform = P * T;

  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(W) * H * 4);
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  const OSMesaContext ctx = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!ctx) throw std::runtime_error("render: OSMesa could not create an OpenGL 3.3 core context");
  // unbind before destroying: Mesa frees the framebuffer of a context only when it is not current
  const std::unique_ptr<std::remove_pointer_t<OSMesaContext>, void (*)(OSMesaContext)> guard(ctx, [](OSMesaContext c) {
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(c);
  });
  if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, W, H)) throw std::runtime_error("render: OSMesaMakeCurrent failed");

  const GLuint program = glCreateProgram();
  glAttachShader(program, compile(GL_VERTEX_SHADER, vertex_shader));
  glAttachShader(program, compile(GL_FRAGMENT_SHADER, fragment_shader));
  glLinkProgram(program);
  glUseProgram(program);
  glUniformMatrix4fv(glGetUniformLocation(program, "transform"), 1, GL_FALSE, transform.data());
  glUniform1i(glGetUniformLocation(program, "lit"), o.lighting ? 1 : 0);
  glUniformMatrix3fv(glGetUniformLocation(program, "rotation"), 1, GL_FALSE, R.data());

  // the colour map as a 256×1 texture: the fragment colour is the map's, not an interpolation
  std::vector<std::uint8_t> lut(256 * 3);
  for (int i = 0; i < 256; ++i) {
    const Rgb c = map_colour(o.colormap, i / 255.0);
    std::copy(c.begin(), c.end(), lut.begin() + 3 * i);
  }
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, lut.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);

  GLuint vao = 0, vbo[3] = {0, 0, 0};
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(3, vbo);
  auto upload = [&](GLuint b, const std::vector<float>& data) {
    glBindBuffer(GL_ARRAY_BUFFER, b);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, 7 * sizeof(float), reinterpret_cast<void*>(6 * sizeof(float)));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glEnableVertexAttribArray(2);
  };
  const auto range = range_of(items, o);
  const GLint mode = glGetUniformLocation(program, "mode"), flat = glGetUniformLocation(program, "flat_colour");

  glViewport(0, 0, W, H);
  glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);

  const auto line_soup = [](const SurfaceMesh& m) {
    std::vector<float> lines;
    lines.reserve(m.edges.size() * 14);
    for (const auto& e : m.edges)
      for (int v : e) {
        const auto& p = m.positions[static_cast<std::size_t>(v)];
        lines.insert(lines.end(), {p[0], p[1], p[2], 0.0f, 0.0f, 1.0f, 0.0f});
      }
    return lines;
  };
  const auto draw = [&](const Drawn& d) {
    const SurfaceMesh& m = *d.mesh;
    if (!m.triangles.empty()) {
      const std::vector<float> surface = triangle_soup(m, d.field(), range);
      upload(vbo[0], surface);
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.0f, 1.0f);
      glUniform1i(mode, d.field() ? 0 : 1);
      glUniform4f(flat, d.colour[0], d.colour[1], d.colour[2], d.colour[3]);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(surface.size() / 7));
      glDisable(GL_POLYGON_OFFSET_FILL);
    }
    const bool lines_only = m.triangles.empty();
    if (!m.edges.empty() && d.use_edges && (lines_only || o.edges)) {
      const std::vector<float> lines = line_soup(m);
      upload(vbo[1], lines);
      glUniform1i(mode, 2);
      if (lines_only)
        glUniform4f(flat, d.colour[0], d.colour[1], d.colour[2], 1.0f);
      else
        glUniform4f(flat, 0.12f, 0.12f, 0.12f, 1.0f);
      glLineWidth(lines_only ? 2.5f * static_cast<float>(ss) : 1.0f);  // annotations stand out from element edges
      glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines.size() / 7));
      glLineWidth(1.0f);
    }
  };
  for (const auto& d : items)
    if (d.colour[3] >= 1.0f || d.field()) draw(d);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (const auto& d : items)
    if (d.colour[3] < 1.0f && !d.field()) draw(d);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glFinish();

  // average ss×ss blocks (OSMesa rows run bottom to top)
  Image image(o.width, o.height);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int j = 0; j < ss; ++j)
        for (int i = 0; i < ss; ++i) {
          const std::uint8_t* p = &buffer[(static_cast<std::size_t>(H - 1 - (y * ss + j)) * W + (x * ss + i)) * 4];
          for (int c = 0; c < 3; ++c) sum[c] += p[c];
        }
      for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = static_cast<std::uint8_t>((sum[c] + ss * ss / 2) / (ss * ss));
    }
  glDeleteBuffers(3, vbo);
  glDeleteVertexArrays(1, &vao);
  glDeleteTextures(1, &texture);
  glDeleteProgram(program);

  // colour bar (drawn from the map itself) and labels
  const double bx0 = 0.84, bx1 = 0.865, by0 = 0.15, by1 = 0.80;
  if (colour_bar) {
    const int x0 = static_cast<int>(bx0 * o.width), x1 = static_cast<int>(bx1 * o.width);
    const int y0 = static_cast<int>((1.0 - by1) * o.height), y1 = static_cast<int>((1.0 - by0) * o.height);
    for (int y = y0; y < y1; ++y) {
      const Rgb c = map_colour(o.colormap, static_cast<double>(y1 - 1 - y) / std::max(1, y1 - y0 - 1));
      for (int x = x0; x < x1; ++x) std::copy(c.begin(), c.end(), image.pixel(x, y));
    }
  }
  RenderOptions labels = o;
  labels.colour_bar = colour_bar;
  const auto project = [&](const std::array<float, 3>& p) {
    const Eigen::Vector4f ndc = transform * Eigen::Vector4f(p[0], p[1], p[2], 1.0f);
    return Eigen::Vector2d(0.5 * (ndc.x() + 1.0), 0.5 * (ndc.y() + 1.0));
  };
  if (labels.colour_bar || !o.title.empty() || o.scale_bar || !o.labels.empty())
    label_image(image, labels, range, bx1, by0, by1, project, 0.5 * scale);
  return image;
}

}  // namespace

}  // namespace flexgrip::viz
