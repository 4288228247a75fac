// Fragment shader control flow against lavapipe: demote to helper invocation
// (shaderDemoteToHelperInvocation) and terminate invocation
// (shaderTerminateInvocation).
#include <gtest/gtest.h>

#include "render/render_fixture.h"
#include "tools/render/scenes.h"

using namespace mosaic_tools;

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
