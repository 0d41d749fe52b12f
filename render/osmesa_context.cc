#include "render/osmesa_context.h"

#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

#include "base/input_error.h"

namespace ltldmp::render {

struct OsmesaContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesa draws the default framebuffer into caller-owned memory, 4 bytes per pixel.
  std::vector<unsigned char> buffer;
  ~Impl() {
    if (context == nullptr) return;
    // Unbinding first lets Mesa free the framebuffer; destroying a current context leaks it.
    if (OSMesaGetCurrentContext() == context) {
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    }
    OSMesaDestroyContext(context);
  }
};

OsmesaContext::OsmesaContext(int width, int height) : width_(width), height_(height) {
  constexpr int kMaxSize = 16384;
  if (width < 1 || width > kMaxSize || height < 1 || height > kMaxSize) {
    throw base::InputError("OsmesaContext: size " + std::to_string(width) + "x" +
                           std::to_string(height) + " out of range; expected width and " +
                           "height in [1, " + std::to_string(kMaxSize) + "]");
  }
  impl_ = std::make_unique<Impl>();
  // llvmpipe's worker threads cost more than they give on our frames (measured on the 5 s pour
  // video, one core: 28 frames/s with LP_NUM_THREADS=0 against 18 with the default); a user's
  // own setting wins. Read by Mesa when the first context is made.
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  // 24 depth bits, 8 stencil bits (MuJoCo's shadows and reflections use the stencil), no
  // accumulation buffer.
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (impl_->context == nullptr) {
    throw std::runtime_error(
        "OsmesaContext: OSMesaCreateContextExt failed (is libosmesa6 "
        "installed and working?)");
  }
  impl_->buffer.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  MakeCurrent();
  const std::string gl = DescribeCurrentGl();
  if (gl.find("Mesa") == std::string::npos) {
    throw std::runtime_error(
        "OsmesaContext: expected Mesa's GL implementation to be current, "
        "got '" +
        gl + "'");
  }
}

OsmesaContext::~OsmesaContext() = default;
OsmesaContext::OsmesaContext(OsmesaContext&&) noexcept = default;
OsmesaContext& OsmesaContext::operator=(OsmesaContext&&) noexcept = default;

void OsmesaContext::MakeCurrent() {
  if (!impl_ || impl_->context == nullptr) {
    throw std::runtime_error("OsmesaContext::MakeCurrent: context was moved from");
  }
  if (OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_) !=
      GL_TRUE) {
    throw std::runtime_error("OsmesaContext: OSMesaMakeCurrent failed for a " +
                             std::to_string(width_) + "x" + std::to_string(height_) + " buffer");
  }
}

std::string OsmesaContext::DescribeCurrentGl() {
  auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s == nullptr ? std::string("?") : std::string(reinterpret_cast<const char*>(s));
  };
  return text(GL_VENDOR) + " / " + text(GL_RENDERER) + " / " + text(GL_VERSION);
}

}  // namespace ltldmp::render
