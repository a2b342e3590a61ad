#include <gtest/gtest.h>
#include "fieldray/integrator.h"
TEST(Integrator, Placeholder) {}
