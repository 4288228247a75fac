// Fragment shader control flow against lavapipe: demote to helper invocation
// (shaderDemoteToHelperInvocation) and terminate invocation
// (shaderTerminateInvocation).
#include <gtest/gtest.h>

#include "render/render_fixture.h"
#include "tools/render/scenes.h"

using namespace mosaic_tools;

namespace {

Scene gradient_scene(const char* fragment) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {0, 0, 0, 1}},
                         {{0.9f, -0.8f, 0.5f, 1}, {1, 0.2f, 0.5f, 1}},
                         {{-0.2f, 0.9f, 0.5f, 1}, {0.3f, 1, 1, 1}}});
  s.fragment_spirv = spirv(fragment);
  s.clear[0] = 0.1f, s.clear[1] = 0.2f, s.clear[2] = 0.3f;
  return s;
}

}  // namespace

// Demoted pixels keep the clear colour; the others' derivatives (green) need
// the demoted neighbours as helpers, so a wrong demote changes them too.
TEST_F(Render, DemoteToHelperInvocation) {
  compare("demote", gradient_scene("demote.frag"), {1.0, 2.0}, 2);
}

// Terminated pixels keep the clear colour (the yellow written before the
// terminate must not land); the rest show the interpolated colour.
TEST_F(Render, TerminateInvocation) {
  compare("terminate", gradient_scene("terminate.frag"), {0.5, 2.0}, 1);
}
