#pragma once
// An off-screen OpenGL context through OSMesa (Mesa's software rasteriser, llvmpipe), so MuJoCo
// can render on headless machines and cluster nodes without a display or a GPU. This is the only
// place in ltldmp that knows which GL context is used (as MuJoCo's sample/record.cc keeps the
// choice in one spot); everything else calls mjr_* functions on whatever context is current.
//
// How GL calls reach OSMesa: Debian's libmujoco.so links no GL library; MuJoCo's renderer loads
// its GL entry points at mjr_makeContext time through the first *GetProcAddress function that
// is already present in the process (glX, EGL or OSMesa). ltldmp::render links libOSMesa and
// nothing else from GL, so the lookup finds OSMesaGetProcAddress and every call goes to Mesa.
// OsmesaContext checks after creation that the current renderer is Mesa's.

#include <memory>
#include <string>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::render {

/// Owns one OSMesa RGBA context with a 24-bit depth and 8-bit stencil buffer, and the colour
/// buffer it draws into. The context is made current on the calling thread by the constructor.
/// Not copyable; movable. A GL context is current on one thread at a time: use one
/// OsmesaContext (and the Renderer built on it) per thread.
class OsmesaContext {
 public:
  /// `width`, `height`: size of the context's default framebuffer in pixels, each in
  /// [1, 16384]. MuJoCo renders into its own offscreen framebuffer, so this size only needs to
  /// be positive; Renderer passes its image size.
  /// Throws base::InputError for a bad size, std::runtime_error if OSMesa cannot create or
  /// bind the context.
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  OsmesaContext(OsmesaContext&&) noexcept;
  OsmesaContext& operator=(OsmesaContext&&) noexcept;

  /// Binds this context to the calling thread (needed after another context was made current).
  /// Throws std::runtime_error if OSMesa refuses.
  void MakeCurrent();

  int width() const { return width_; }
  int height() const { return height_; }

  /// GL_VENDOR / GL_RENDERER / GL_VERSION of the current context, e.g. "Mesa / llvmpipe (LLVM
  /// 15.0.6, 256 bits) / 4.5 (Compatibility Profile) Mesa 22.3.6".
  static std::string DescribeCurrentGl();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace ltldmp::render
