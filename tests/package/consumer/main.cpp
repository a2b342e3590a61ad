// Renders a data file (or a scene file) and prints the largest peak density M.
#include <fieldray/fieldray.h>

#include <algorithm>
#include <cstdio>

int main(int argc, char** argv) try {
  auto session = fieldray::Session::open(argc > 1 ? argv[1] : "scene.json");
  const auto desc =
      session->parse(session->withOverrides({}, {"image.width=64", "image.height=48"}));
  const fieldray::Rendering rendering = session->render(desc);
  const std::vector<float>& M = rendering.image.channel("M");
  std::printf("fieldray %s: M max %g\n", fieldray::version(),
              *std::max_element(M.begin(), M.end()));
} catch (const fieldray::InputError& e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 2;
}
