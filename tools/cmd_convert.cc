// gymsim convert: the MJCF of a model as gymsim loads it (a URDF translated by MuJoCo, with its
// motors; an MJCF with its includes expanded), to edit and run as any model.
#include <cstdio>

#include "plugins/base/atomic_file.h"
#include "plugins/base/exit_status.h"
#include "plugins/mujoco/mjcf_includes.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/mujoco/urdf.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_convert(CLI::App& app) {
  struct Args {
    std::string in, out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand(
      "convert",
      "write the MJCF that gymsim runs for a model: a URDF as MuJoCo translates it, "
      "with gear-1 motors on q2..qn where it has none; an MJCF with its includes");
  c->add_option("model", args->in, "the URDF or MJCF file")->required();
  c->add_option("-o,--output", args->out, "the MJCF file to write")->required();
  auto run = [args] {
    check_distinct_files({{"-o", args->out}, {"the model", args->in, false}});
    const bool from_urdf = is_urdf(args->in);
    const UrdfMjcf urdf = from_urdf ? urdf_to_mjcf(args->in) : UrdfMjcf{};
    const std::string xml = from_urdf ? urdf.xml : expand_mjcf(args->in).xml;
    load_model_from_string(xml, args->in);  // what is written loads
    AtomicFile f(args->out);
    f.write(xml);
    f.commit();
    std::string motors;
    for (const std::string& j : urdf.motors_added) motors += (motors.empty() ? "" : ", ") + j;
    std::fprintf(stderr, "convert: wrote %s%s\n", args->out.c_str(),
                 motors.empty() ? "" : (" (a motor of gear 1 on " + motors + ")").c_str());
    return kExitOk;
  };
  return {run, {{"out", "-o"}, {"in", "model"}}};
}

}  // namespace gymsim::tools
