// gymsim genmodel --links "m,I,l,a;..." [--convention gymnast|chain] -o FILE.xml
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "plugins/base/atomic_file.h"
#include "plugins/base/exit_status.h"
#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/model_builder.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_genmodel(CLI::App& app) {
  struct Args {
    std::string links, out, name;
    std::string convention = to_string(ChainSpec{}.convention);
    ChainSpec spec;  // gravity, source; the rest from the arguments below
  };
  auto args = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("genmodel", "write a robot MJCF from link parameters");
  using L = ChainLimits;
  c->add_option("--links", args->links,
                fmt::format("m,I,l,a per link (kg, kg m^2, m, m), links separated by ';': 2 to "
                            "{} links, m in [{:g}, {:g}], I in [0, {:g}], l in [{:g}, {:g}], a in "
                            "[0, l]",
                            L::links_max, L::mass_min, L::mass_max, L::inertia_max, L::length_min,
                            L::length_max))
      ->required();
  c->add_option("--convention", args->convention,
                "gymnast (q = 0 hangs down) or chain (q = 0 upright)")
      ->capture_default_str();
  c->add_option("-o,--output", args->out, "output MJCF file")->required();
  c->add_option("--name", args->name, "model name (default: the file's stem)");
  c->add_option("--gravity", args->spec.gravity,
                fmt::format("|g| [m/s^2], in (0, {:g}]", L::gravity_max))
      ->capture_default_str();
  c->add_option("--source", args->spec.source,
                "where the numbers come from (written into the file)");
  auto run = [args] {
    ChainSpec spec = args->spec;
    spec.links = parse_links(args->links);
    spec.convention = parse_convention(args->convention);
    spec.name = args->name.empty() ? std::filesystem::path(args->out).stem().string() : args->name;
    const std::string xml = chain_mjcf(spec);
    // check that MuJoCo compiles it into the chain we meant before writing it
    ModelPtr m = load_model_from_string(xml, args->out);
    inspect_chain(m.get());
    check_free_swing(m.get());
    AtomicFile f(args->out);
    f.write(xml);
    f.commit();
    std::fprintf(stderr, "genmodel: wrote %s (%zu links, %s convention)\n", args->out.c_str(),
                 spec.links.size(), to_string(spec.convention));
    return kExitOk;
  };
  return {run, {}};
}

}  // namespace gymsim::tools
