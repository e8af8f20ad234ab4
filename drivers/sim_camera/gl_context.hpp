#pragma once
// A headless OpenGL context for MuJoCo's renderer, without a window system:
// EGL first (Mesa's surfaceless platform, then the default display), GLX on a
// pbuffer where a DISPLAY exists, and none at all otherwise. MuJoCo 2.2 needs a
// compatibility-profile context, so that is what is requested. A context that
// cannot be had is not an error: ok() is false and description() says why, so
// the camera can fall back to its degraded image.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace seedumi {

enum class GlBackend : std::uint8_t { Auto = 0, Egl, Glx, None };

std::string_view gl_backend_name(GlBackend backend);

// Environment override, read where a context is made: SEEDUMI_SIM_CAMERA_GL =
// auto | egl | glx | none. Unset or empty: nullopt. Anything else throws
// ConfigError naming the variable and the value.
inline constexpr const char* kGlBackendEnvVar = "SEEDUMI_SIM_CAMERA_GL";
std::optional<GlBackend> gl_backend_from_environment();

class HeadlessGlContext {
 public:
  // Tries the requested backend (Auto: EGL, then GLX); the context is left
  // current on the calling thread. Never throws for a missing OpenGL.
  explicit HeadlessGlContext(GlBackend request);
  ~HeadlessGlContext();
  HeadlessGlContext(const HeadlessGlContext&) = delete;
  HeadlessGlContext& operator=(const HeadlessGlContext&) = delete;

  bool ok() const;
  GlBackend backend() const;  // the one in use; None when !ok()
  // "EGL 1.5 surfaceless: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Compatibility Profile)
  // Mesa 22.3.6", or, when !ok(), every reason a backend was refused.
  const std::string& description() const;
  // Binds the context to the calling thread (true on success).
  bool make_current();
  void release_current();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi
