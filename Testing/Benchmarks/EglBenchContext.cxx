// SPDX-License-Identifier: BSD-3-Clause
// bvhv_egl_bench's GL context: the GLEW shim, an EGL context of its own (a
// pbuffer surface, a desktop GL 4.5 core context) and the
// vtkGenericOpenGLRenderWindow that VTK renders through on it.
#include "EglBenchCommon.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>

#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <string>

// ------------------------------------------------------- GLEW shim ----
// Debian's GLEW is a GLX build: glewInit() loads every GL entry point
// (glewContextInit) and then fails in glxewInit() with
// GLEW_ERROR_NO_GLX_DISPLAY, since an EGL context has no GLX display. VTK
// then leaves the window uninitialised and calls glewInit() again on every
// frame (logging "GLEW could not be initialized" and marking the context as
// new each time). This definition, exported from the executable
// (--export-dynamic-symbol=glewInit), comes before libGLEW's in symbol
// lookup: it calls the real one and reports success when the GL part
// succeeded and only the GLX part failed. BVHV_EGL_NO_GLEW_SHIM=1 turns it off.
extern "C" GLenum GLEWAPIENTRY glewInit(void)
{
  using Fn = GLenum (*)();
  static Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real)
  {
    std::fprintf(stderr, "glewInit shim: no libGLEW glewInit (%s)\n", dlerror());
    return GLEW_ERROR_NO_GL_VERSION;
  }
  const GLenum r = real();
  static const bool off = std::getenv("BVHV_EGL_NO_GLEW_SHIM") != nullptr;
  return (r == GLEW_ERROR_NO_GLX_DISPLAY && !off) ? GLenum(GLEW_OK) : r;
}

namespace bvhv::eglbench
{

namespace
{

const char* eglErrorName(EGLint e)
{
  switch (e)
  {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error";
  }
}

bool fail(const char* what)
{
  const EGLint e = eglGetError();
  std::fprintf(stderr, "EGL: %s failed (%s, 0x%x)\n", what, eglErrorName(e), unsigned(e));
  return false;
}

} // namespace

bool makeEglContext(Egl& egl, const std::string& platform, int device, int width, int height)
{
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::printf("EGL client extensions: %s\n", clientExt ? clientExt : "(none)");
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
    eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (platform == "device")
  {
    auto queryDevices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (!queryDevices || !getPlatformDisplay)
    {
      std::fprintf(stderr, "EGL: no eglQueryDevicesEXT / eglGetPlatformDisplayEXT\n");
      return false;
    }
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (!queryDevices(16, devices, &count) || count < 1)
    {
      return fail("eglQueryDevicesEXT");
    }
    for (EGLint i = 0; i < count; ++i)
    {
      const char* ext = queryDeviceString ? queryDeviceString(devices[i], EGL_EXTENSIONS) : nullptr;
      std::printf("EGL device %d: %s\n", int(i), ext ? ext : "(no extensions)");
    }
    if (device >= count)
    {
      std::fprintf(stderr, "EGL: device %d asked for, %d found\n", device, int(count));
      return false;
    }
    egl.display = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[device], nullptr);
    egl.how = "EGL_EXT_platform_device, device " + std::to_string(device) + " of " +
      std::to_string(count);
  }
  else if (platform == "surfaceless")
  {
    if (!getPlatformDisplay)
    {
      std::fprintf(stderr, "EGL: no eglGetPlatformDisplayEXT\n");
      return false;
    }
    egl.display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    egl.how = "EGL_MESA_platform_surfaceless";
  }
  else
  {
    egl.display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    egl.how = "EGL_DEFAULT_DISPLAY";
  }
  if (egl.display == EGL_NO_DISPLAY)
  {
    return fail("getting a display");
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(egl.display, &major, &minor))
  {
    return fail("eglInitialize");
  }
  std::printf("EGL %d.%d, vendor %s, display: %s\n", int(major), int(minor),
    eglQueryString(egl.display, EGL_VENDOR), egl.how.c_str());
  const EGLint configAttribs[] = { EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8,
    EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24,
    EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE };
  EGLConfig config;
  EGLint configs = 0;
  if (!eglChooseConfig(egl.display, configAttribs, &config, 1, &configs) || configs < 1)
  {
    return fail("eglChooseConfig (pbuffer, RGBA8, depth 24, desktop GL)");
  }
  const EGLint pbufferAttribs[] = { EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE };
  egl.surface = eglCreatePbufferSurface(egl.display, config, pbufferAttribs);
  if (egl.surface == EGL_NO_SURFACE)
  {
    return fail("eglCreatePbufferSurface");
  }
  if (!eglBindAPI(EGL_OPENGL_API))
  {
    return fail("eglBindAPI(EGL_OPENGL_API)");
  }
  const EGLint contextAttribs[] = { EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE };
  egl.context = eglCreateContext(egl.display, config, EGL_NO_CONTEXT, contextAttribs);
  if (egl.context == EGL_NO_CONTEXT)
  {
    return fail("eglCreateContext (GL 4.5 core)");
  }
  if (!eglMakeCurrent(egl.display, egl.surface, egl.surface, egl.context))
  {
    return fail("eglMakeCurrent");
  }
  return true;
}

void attachWindow(vtkGenericOpenGLRenderWindow* window, Egl& egl, int size)
{
  // VTK asks the window to make its context current and whether it is: the
  // context is ours, current on this thread for the whole run.
  vtkNew<vtkCallbackCommand> makeCurrent;
  makeCurrent->SetClientData(&egl);
  makeCurrent->SetCallback([](vtkObject*, unsigned long, void* clientData, void*) {
    auto* e = static_cast<Egl*>(clientData);
    if (eglGetCurrentContext() != e->context)
    {
      eglMakeCurrent(e->display, e->surface, e->surface, e->context);
    }
  });
  window->AddObserver(vtkCommand::WindowMakeCurrentEvent, makeCurrent);
  window->SetMultiSamples(0);
  window->SetReadyForRendering(true);
  window->SetIsCurrent(true);
  window->SetSize(size, size);
  window->InitializeFromCurrentContext();
}

void destroyEglContext(Egl& egl)
{
  eglMakeCurrent(egl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(egl.display, egl.context);
  eglDestroySurface(egl.display, egl.surface);
  eglTerminate(egl.display);
}

const char* glString(GLenum name)
{
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "(null)";
}

} // namespace bvhv::eglbench
