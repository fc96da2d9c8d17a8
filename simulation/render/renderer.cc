#include "simulation/render/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include "components/common/demand.h"
#include "components/common/random/random.h"

namespace mqa::sim {
namespace {

// Interleaved vertex: position and normal in the object frame O, linear colour,
// pose slot (0 = bin) and instance id.
struct Vertex {
  float p[3];
  float n[3];
  uint8_t color[4];
  uint16_t slot;
  uint16_t id;
};
static_assert(sizeof(Vertex) == 32);

constexpr int kCylinderSegments = 24;
constexpr int kSphereStacks = 8;
constexpr int kSphereSlices = 16;
constexpr int kSilhouetteBatch = 64;  // tiles per silhouette pass (64 * 224 rows < 16384)
constexpr int kNoiseTableSize = 1 << 16;

struct Mesh {
  std::vector<Vertex>* vertices;
  std::vector<uint32_t>* indices;
  uint16_t slot;
  uint16_t id;
  uint8_t color[4];

  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    Vertex v{};
    for (int i = 0; i < 3; ++i) {
      v.p[i] = static_cast<float>(p[i]);
      v.n[i] = static_cast<float>(n[i]);
    }
    std::memcpy(v.color, color, 4);
    v.slot = slot;
    v.id = id;
    vertices->push_back(v);
  }
  uint32_t next() const { return static_cast<uint32_t>(vertices->size()); }
  void Tri(uint32_t a, uint32_t b, uint32_t c) {
    indices->push_back(a);
    indices->push_back(b);
    indices->push_back(c);
  }
};

void SetColor(const Rgb& rgb, Mesh* mesh) {
  for (int i = 0; i < 3; ++i) {
    mesh->color[i] = static_cast<uint8_t>(std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255.0f));
  }
  mesh->color[3] = 255;
}

void AppendBox(const Eigen::Isometry3d& X, const Eigen::Vector3d& half, Mesh* mesh) {
  const Eigen::Matrix3d R = X.linear();
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const uint32_t base = mesh->next();
      for (const auto& [sa, sb] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        Eigen::Vector3d p;
        p[axis] = sign * half[axis];
        p[a] = sa * half[a];
        p[b] = sb * half[b];
        mesh->Add(X * p, R * n);
      }
      mesh->Tri(base, base + 1, base + 2);
      mesh->Tri(base, base + 2, base + 3);
    }
  }
}

void AppendCylinder(const Eigen::Isometry3d& X, double radius, double half_length, Mesh* mesh) {
  const Eigen::Matrix3d R = X.linear();
  const uint32_t side = mesh->next();
  for (int i = 0; i <= kCylinderSegments; ++i) {
    const double t = 2.0 * std::numbers::pi * i / kCylinderSegments;
    const Eigen::Vector3d n(std::cos(t), std::sin(t), 0.0);
    mesh->Add(X * Eigen::Vector3d(radius * n.x(), radius * n.y(), -half_length), R * n);
    mesh->Add(X * Eigen::Vector3d(radius * n.x(), radius * n.y(), half_length), R * n);
  }
  for (int i = 0; i < kCylinderSegments; ++i) {
    const uint32_t a = side + 2 * i;
    mesh->Tri(a, a + 2, a + 3);
    mesh->Tri(a, a + 3, a + 1);
  }
  for (int sign : {-1, 1}) {
    const Eigen::Vector3d n(0, 0, sign);
    const uint32_t centre = mesh->next();
    mesh->Add(X * Eigen::Vector3d(0, 0, sign * half_length), R * n);
    for (int i = 0; i <= kCylinderSegments; ++i) {
      const double t = 2.0 * std::numbers::pi * i / kCylinderSegments;
      mesh->Add(X * Eigen::Vector3d(radius * std::cos(t), radius * std::sin(t), sign * half_length),
                R * n);
    }
    for (int i = 0; i < kCylinderSegments; ++i) mesh->Tri(centre, centre + 1 + i, centre + 2 + i);
  }
}

void AppendSphere(const Eigen::Isometry3d& X, double radius, Mesh* mesh) {
  const Eigen::Matrix3d R = X.linear();
  const uint32_t base = mesh->next();
  for (int i = 0; i <= kSphereStacks; ++i) {
    const double phi = std::numbers::pi * i / kSphereStacks;
    for (int j = 0; j <= kSphereSlices; ++j) {
      const double theta = 2.0 * std::numbers::pi * j / kSphereSlices;
      const Eigen::Vector3d n(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                              std::cos(phi));
      mesh->Add(X * (radius * n), R * n);
    }
  }
  const uint32_t row = kSphereSlices + 1;
  for (int i = 0; i < kSphereStacks; ++i) {
    for (int j = 0; j < kSphereSlices; ++j) {
      const uint32_t a = base + i * row + j;
      mesh->Tri(a, a + row, a + row + 1);
      mesh->Tri(a, a + row + 1, a + 1);
    }
  }
}

void AppendShape(const Shape& shape, Mesh* mesh) {
  SetColor(shape.color, mesh);
  switch (shape.kind) {
    case ShapeKind::kBox:
      AppendBox(shape.X_OS, shape.size, mesh);
      break;
    case ShapeKind::kCylinder:
      AppendCylinder(shape.X_OS, shape.size.x(), shape.size.z(), mesh);
      break;
    case ShapeKind::kSphere:
      AppendSphere(shape.X_OS, shape.size.x(), mesh);
      break;
  }
}

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 p_O;
layout(location = 1) in vec3 n_O;
layout(location = 2) in vec4 color;
layout(location = 3) in uvec2 slot_id;
layout(std140) uniform Poses { mat4 X_CO[1001]; };
uniform mat4 projection;
out vec3 v_normal_C;
out vec3 v_color;
flat out uint v_id;
void main() {
  mat4 X = X_CO[slot_id.x];
  v_normal_C = mat3(X) * n_O;
  v_color = color.rgb;
  v_id = slot_id.y;
  gl_Position = projection * (X * vec4(p_O, 1.0));
}
)";

const char* kShadeFragmentShader = R"(#version 330 core
in vec3 v_normal_C;
in vec3 v_color;
flat in uint v_id;
uniform vec3 light_C;
uniform float ambient;
uniform float diffuse;
layout(location = 0) out vec4 out_color;
layout(location = 1) out uint out_id;
void main() {
  vec3 n = normalize(v_normal_C);
  // Surfaces face the camera (-z in C); flip normals seen from behind.
  if (n.z > 0.0) n = -n;
  float lambert = max(dot(n, light_C), 0.0);
  vec3 linear = v_color * (ambient + diffuse * lambert);
  vec3 srgb = mix(12.92 * linear, 1.055 * pow(linear, vec3(1.0 / 2.4)) - 0.055,
                  step(vec3(0.0031308), linear));
  out_color = vec4(clamp(srgb, 0.0, 1.0), 1.0);
  out_id = v_id;
}
)";

const char* kMaskFragmentShader = R"(#version 330 core
layout(location = 0) out vec4 out_mask;
void main() { out_mask = vec4(1.0); }
)";

GLuint Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("renderer: shader compile failed: ") + log);
  }
  return shader;
}

GLuint Link(const char* vs, const char* fs) {
  const GLuint program = glCreateProgram();
  const GLuint v = Compile(GL_VERTEX_SHADER, vs), f = Compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(program, v);
  glAttachShader(program, f);
  glLinkProgram(program);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("renderer: shader link failed: ") + log);
  }
  glUniformBlockBinding(program, glGetUniformBlockIndex(program, "Poses"), 0);
  return program;
}

void StoreMatrix(const Eigen::Matrix4d& m, float* out) {
  // Column-major, as std140 mat4 and glUniformMatrix4fv(transpose = false) expect.
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[4 * c + r] = static_cast<float>(m(r, c));
}

}  // namespace

struct Renderer::Impl {
  Impl(const CameraModel& c, const RendererOptions& o) : camera(c), options(o) {}
  CameraModel camera;
  RendererOptions options;
  OSMesaContext context = nullptr;
  std::vector<uint8_t> os_buffer;  // OSMesa's default framebuffer (unused, 1 x 1)
  int width = 0, height = 0;
  double depth_a = 0, depth_b = 0;  // z_ndc = a + b / z

  GLuint vao = 0, vbo = 0, ibo = 0, ubo = 0;
  GLuint shade_program = 0, mask_program = 0;
  GLuint fbo = 0, color_rb = 0, id_rb = 0, depth_rb = 0;
  GLuint mask_fbo = 0, mask_rb = 0;

  // Index ranges: [bin + all solid shapes][all visual-only shapes].
  struct Range {
    uint32_t first = 0, count = 0;
  };
  Range solid_all, detail_all;
  std::vector<Range> solid, detail;  // per object
  std::vector<int> ids;
  std::vector<float> poses;  // (1 + n) mat4, X_CO, column-major
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;

  std::vector<float> noise_table;  // standard normal samples
  Rng noise_rng{0};

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(context, os_buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
    }
  }

  void UploadPoses(const std::vector<Eigen::Isometry3d>& X_WO) {
    if (X_WO.size() != ids.size()) {
      throw std::invalid_argument("renderer: X_WO has " + std::to_string(X_WO.size()) +
                                  " poses for " + std::to_string(ids.size()) + " objects");
    }
    const Eigen::Isometry3d X_CW = camera.X_WC().inverse();
    StoreMatrix(X_CW.matrix(), poses.data());
    for (std::size_t k = 0; k < X_WO.size(); ++k) {
      if (!X_WO[k].matrix().allFinite()) {
        throw std::invalid_argument("renderer: X_WO of object " + std::to_string(ids[k]) +
                                    " is not finite");
      }
      StoreMatrix((X_CW * X_WO[k]).matrix(), poses.data() + 16 * (k + 1));
    }
    glBindBuffer(GL_UNIFORM_BUFFER, ubo);
    glBufferSubData(GL_UNIFORM_BUFFER, 0, poses.size() * sizeof(float), poses.data());
  }

  void Draw(Range r) const {
    if (r.count == 0) return;
    glDrawElements(GL_TRIANGLES, r.count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(std::uintptr_t(r.first) * sizeof(uint32_t)));
  }

  void AddNoise(RenderedFrame* frame, const RenderOutputs& outputs) {
    // Noise from a fixed table of normal samples at a seeded offset per row:
    // deterministic for a seed and cheap enough for every frame.
    const uint32_t mask = kNoiseTableSize - 1;
    if (outputs.rgb && options.rgb_noise_stddev > 0.0) {
      const float s = static_cast<float>(options.rgb_noise_stddev);
      uint8_t* px = reinterpret_cast<uint8_t*>(frame->rgb.data.data());
      const int row = 3 * width;
      for (int v = 0; v < height; ++v) {
        uint32_t o = static_cast<uint32_t>(noise_rng.NextU64());
        for (int i = 0; i < row; ++i) {
          const float x = px[v * row + i] + s * noise_table[(o + i) & mask];
          px[v * row + i] = static_cast<uint8_t>(std::clamp(std::lround(x), 0L, 255L));
        }
      }
    }
    if (outputs.depth && options.depth_noise_m > 0.0) {
      const float s = static_cast<float>(options.depth_noise_m);
      for (int v = 0; v < height; ++v) {
        uint32_t o = static_cast<uint32_t>(noise_rng.NextU64());
        float* d = frame->depth_m.data.data() + v * width;
        for (int u = 0; u < width; ++u) d[u] += s * d[u] * d[u] * noise_table[(o + u) & mask];
      }
    }
  }
};

Renderer::Renderer(const CameraModel& camera, const RendererOptions& options)
    : impl_(std::make_unique<Impl>(camera, options)) {
  Impl& m = *impl_;
  m.width = camera.width();
  m.height = camera.height();
  if (!(options.near_m > 0.0) || !(options.far_m > options.near_m)) {
    throw std::invalid_argument("renderer: need 0 < near_m < far_m");
  }
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  m.context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (m.context == nullptr) {
    throw std::runtime_error("renderer: OSMesa cannot create a GL 3.3 core context");
  }
  m.os_buffer.assign(4, 0);
  m.MakeCurrent();

  m.shade_program = Link(kVertexShader, kShadeFragmentShader);
  m.mask_program = Link(kVertexShader, kMaskFragmentShader);

  // Projection from the intrinsics: row v of the image is row v of the
  // framebuffer (no flip on read back), pixel centres at integer u, v.
  const CameraIntrinsics& k = camera.intrinsics();
  const double n = options.near_m, f = options.far_m;
  m.depth_a = (f + n) / (f - n);
  m.depth_b = -2.0 * f * n / (f - n);
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = 2.0 * k.fx / k.width;
  projection(0, 2) = 2.0 * (k.cx + 0.5) / k.width - 1.0;
  projection(1, 1) = 2.0 * k.fy / k.height;
  projection(1, 2) = 2.0 * (k.cy + 0.5) / k.height - 1.0;
  projection(2, 2) = m.depth_a;
  projection(2, 3) = m.depth_b;
  projection(3, 2) = 1.0;
  float p[16];
  StoreMatrix(projection, p);
  const Eigen::Vector3d l_C =
      (camera.X_WC().linear().transpose() * options.light_direction_W).normalized();
  for (GLuint program : {m.shade_program, m.mask_program}) {
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE, p);
  }
  glUseProgram(m.shade_program);
  glUniform3f(glGetUniformLocation(m.shade_program, "light_C"), float(l_C.x()), float(l_C.y()),
              float(l_C.z()));
  glUniform1f(glGetUniformLocation(m.shade_program, "ambient"), options.ambient);
  glUniform1f(glGetUniformLocation(m.shade_program, "diffuse"), options.diffuse);

  // Main target: colour, instance id, float depth.
  glGenFramebuffers(1, &m.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  GLuint rbs[3];
  glGenRenderbuffers(3, rbs);
  m.color_rb = rbs[0];
  m.id_rb = rbs[1];
  m.depth_rb = rbs[2];
  const GLenum formats[3] = {GL_RGBA8, GL_R16UI, GL_DEPTH_COMPONENT32F};
  const GLenum points[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_DEPTH_ATTACHMENT};
  for (int i = 0; i < 3; ++i) {
    glBindRenderbuffer(GL_RENDERBUFFER, rbs[i]);
    glRenderbufferStorage(GL_RENDERBUFFER, formats[i], m.width, m.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, points[i], GL_RENDERBUFFER, rbs[i]);
  }
  const GLenum draw_buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, draw_buffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("renderer: main framebuffer incomplete");
  }
  // Silhouette target: kSilhouetteBatch tiles stacked vertically, one byte per pixel.
  glGenFramebuffers(1, &m.mask_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m.mask_fbo);
  glGenRenderbuffers(1, &m.mask_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, m.mask_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_R8, m.width, m.height * kSilhouetteBatch);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.mask_rb);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("renderer: silhouette framebuffer incomplete");
  }

  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glGenBuffers(1, &m.ibo);
  glGenBuffers(1, &m.ubo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glEnableVertexAttribArray(2);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, p)));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, n)));
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, color)));
  glVertexAttribIPointer(3, 2, GL_UNSIGNED_SHORT, sizeof(Vertex),
                         reinterpret_cast<void*>(offsetof(Vertex, slot)));
  glBindBuffer(GL_UNIFORM_BUFFER, m.ubo);
  glBufferData(GL_UNIFORM_BUFFER, (kMaxObjects + 1) * 16 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, m.ubo);

  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);

  Rng table_rng = Rng(options.noise_seed).Fork("noise_table");
  m.noise_table.resize(kNoiseTableSize);
  for (float& x : m.noise_table) x = static_cast<float>(table_rng.Normal());
  m.noise_rng = Rng(options.noise_seed).Fork("noise_offsets");

  SetObjects({});
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  if (m.context == nullptr) return;
  if (OSMesaMakeCurrent(m.context, m.os_buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ibo);
    glDeleteBuffers(1, &m.ubo);
    glDeleteVertexArrays(1, &m.vao);
    const GLuint rbs[4] = {m.color_rb, m.id_rb, m.depth_rb, m.mask_rb};
    glDeleteRenderbuffers(4, rbs);
    glDeleteFramebuffers(1, &m.fbo);
    glDeleteFramebuffers(1, &m.mask_fbo);
    glDeleteProgram(m.shade_program);
    glDeleteProgram(m.mask_program);
  }
  OSMesaDestroyContext(m.context);
}

void Renderer::SetObjects(const std::vector<ObjectGeometry>& objects) {
  Impl& m = *impl_;
  if (objects.size() > std::size_t(kMaxObjects)) {
    throw std::invalid_argument("renderer: more than " + std::to_string(kMaxObjects) + " objects");
  }
  std::vector<int> ids;
  for (const ObjectGeometry& object : objects) {
    if (object.id < 1 || object.id > 65535) {
      throw std::invalid_argument("renderer: object id " + std::to_string(object.id) +
                                  " outside [1, 65535]");
    }
    if (std::find(ids.begin(), ids.end(), object.id) != ids.end()) {
      throw std::invalid_argument("renderer: object id " + std::to_string(object.id) + " repeated");
    }
    ids.push_back(object.id);
    for (const Shape& shape : object.shapes) {
      const int used = shape.kind == ShapeKind::kBox        ? 3
                       : shape.kind == ShapeKind::kCylinder ? 1
                                                            : 0;
      bool ok = shape.X_OS.matrix().allFinite() && shape.size.allFinite() && shape.size.x() > 0;
      if (used == 3) ok = ok && shape.size.y() > 0 && shape.size.z() > 0;
      if (used == 1) ok = ok && shape.size.z() > 0;
      if (!ok) {
        throw std::invalid_argument("renderer: object " + std::to_string(object.id) + " (" +
                                    object.category +
                                    "): shape size must be positive and finite, pose finite");
      }
    }
  }

  m.vertices.clear();
  m.indices.clear();
  m.ids = ids;
  m.solid.assign(objects.size(), {});
  m.detail.assign(objects.size(), {});
  Mesh mesh{&m.vertices, &m.indices, 0, 0, {}};

  // Bin: table, floor and four walls (slot 0, identity pose, id 0).
  const BinAppearance& bin = m.options.bin;
  if (bin.draw) {
    const double h = bin.inner_half_m, t = bin.wall_thickness_m, w = bin.wall_height_m;
    auto box = [&](Eigen::Vector3d centre, Eigen::Vector3d half, const Rgb& color) {
      SetColor(color, &mesh);
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = centre;
      AppendBox(X, half, &mesh);
    };
    box({0, 0, -t - 0.02}, {2.0, 2.0, 0.02}, bin.table_color);
    box({0, 0, -t / 2}, {h + t, h + t, t / 2}, bin.floor_color);
    box({h + t / 2, 0, w / 2}, {t / 2, h + t, w / 2}, bin.wall_color);
    box({-h - t / 2, 0, w / 2}, {t / 2, h + t, w / 2}, bin.wall_color);
    box({0, h + t / 2, w / 2}, {h, t / 2, w / 2}, bin.wall_color);
    box({0, -h - t / 2, w / 2}, {h, t / 2, w / 2}, bin.wall_color);
  }
  for (int pass = 0; pass < 2; ++pass) {
    const bool details = pass == 1;
    if (details) m.detail_all.first = static_cast<uint32_t>(m.indices.size());
    for (std::size_t k = 0; k < objects.size(); ++k) {
      mesh.slot = static_cast<uint16_t>(k + 1);
      mesh.id = static_cast<uint16_t>(objects[k].id);
      Impl::Range& range = details ? m.detail[k] : m.solid[k];
      range.first = static_cast<uint32_t>(m.indices.size());
      for (const Shape& shape : objects[k].shapes) {
        if (shape.visual_only == details) AppendShape(shape, &mesh);
      }
      range.count = static_cast<uint32_t>(m.indices.size()) - range.first;
    }
    if (!details) m.solid_all = {0, static_cast<uint32_t>(m.indices.size())};
  }
  m.detail_all.count = static_cast<uint32_t>(m.indices.size()) - m.detail_all.first;
  m.poses.assign(16 * (objects.size() + 1), 0.0f);

  m.MakeCurrent();
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, m.vertices.size() * sizeof(Vertex), m.vertices.data(),
               GL_STATIC_DRAW);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, m.indices.size() * sizeof(uint32_t), m.indices.data(),
               GL_STATIC_DRAW);
}

int Renderer::num_objects() const { return static_cast<int>(impl_->ids.size()); }

void Renderer::Render(const std::vector<Eigen::Isometry3d>& X_WO, RenderedFrame* frame,
                      const RenderOutputs& outputs) {
  MQA_DEMAND(frame != nullptr);
  Impl& m = *impl_;
  m.MakeCurrent();
  m.UploadPoses(X_WO);

  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glViewport(0, 0, m.width, m.height);
  const GLfloat background[4] = {0, 0, 0, 1};
  const GLuint no_id[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, background);
  glClearBufferuiv(GL_COLOR, 1, no_id);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(m.shade_program);
  glBindVertexArray(m.vao);
  glDepthFunc(GL_LESS);
  m.Draw(m.solid_all);
  if (m.detail_all.count > 0) {
    // Printed details lie on (or just above) the surface they decorate.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-1.0f, -4.0f);
    glDepthFunc(GL_LEQUAL);
    m.Draw(m.detail_all);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  if (outputs.rgb) {
    frame->rgb.Resize(m.width, m.height);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, m.width, m.height, GL_RGB, GL_UNSIGNED_BYTE, frame->rgb.data.data());
  }
  if (outputs.ids) {
    frame->ids.Resize(m.width, m.height);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, m.width, m.height, GL_RED_INTEGER, GL_UNSIGNED_SHORT,
                 frame->ids.data.data());
  }
  if (outputs.depth) {
    frame->depth_m.Resize(m.width, m.height);
    float* d = frame->depth_m.data.data();
    glReadPixels(0, 0, m.width, m.height, GL_DEPTH_COMPONENT, GL_FLOAT, d);
    // Window depth d = (z_ndc + 1) / 2 with z_ndc = a + b / z, z along the axis.
    const double a = m.depth_a, b = m.depth_b;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t i = 0, n = frame->depth_m.data.size(); i < n; ++i) {
      d[i] = d[i] >= 1.0f ? nan : static_cast<float>(b / (2.0 * d[i] - 1.0 - a));
    }
  }
  m.AddNoise(frame, outputs);
}

void Renderer::RenderSilhouettes(const std::vector<Eigen::Isometry3d>& X_WO, Silhouettes* out) {
  MQA_DEMAND(out != nullptr);
  Impl& m = *impl_;
  m.MakeCurrent();
  m.UploadPoses(X_WO);
  const int n = num_objects();
  out->width = m.width;
  out->height = m.height;
  out->count = n;
  out->data.resize(std::size_t(n) * m.width * m.height);

  glBindFramebuffer(GL_FRAMEBUFFER, m.mask_fbo);
  glUseProgram(m.mask_program);
  glBindVertexArray(m.vao);
  glDisable(GL_DEPTH_TEST);
  const GLfloat zero[4] = {0, 0, 0, 0};
  for (int first = 0; first < n; first += kSilhouetteBatch) {
    const int batch = std::min(kSilhouetteBatch, n - first);
    glViewport(0, 0, m.width, m.height * batch);
    glClearBufferfv(GL_COLOR, 0, zero);
    for (int j = 0; j < batch; ++j) {
      glViewport(0, j * m.height, m.width, m.height);
      m.Draw(m.solid[first + j]);
      m.Draw(m.detail[first + j]);
    }
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, m.width, m.height * batch, GL_RED, GL_UNSIGNED_BYTE,
                 out->data.data() + std::size_t(first) * m.width * m.height);
  }
  glEnable(GL_DEPTH_TEST);
  for (uint8_t& x : out->data) x = x != 0;
}

const CameraModel& Renderer::camera() const { return impl_->camera; }
const RendererOptions& Renderer::options() const { return impl_->options; }

std::string Renderer::gl_description() const {
  impl_->MakeCurrent();
  return std::string(reinterpret_cast<const char*>(glGetString(GL_VERSION))) + " / " +
         reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

}  // namespace mqa::sim
