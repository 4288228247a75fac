#include "api/vk_fixture.h"
