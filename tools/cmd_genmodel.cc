// gymsim genmodel: a robot's MJCF file from its link parameters.
#include <cstdio>
#include <filesystem>

#include "plugins/base/exit_status.h"
#include "plugins/mujoco/model_builder.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_genmodel(CLI::App& app) {
  struct Args {
    std::string links, out, name;
    std::string convention = to_string(ChainSpec{}.convention);
    ChainSpec spec;  // gravity, source; the rest from the arguments below
  };
  auto args = std::make_shared<Args>();
  const CommandDoc& doc = genmodel_doc();
  CLI::App* c = app.add_subcommand(doc.name, doc.description);
  c->add_option("--links", args->links, doc["links"] + "; as m,I,l,a;m,I,l,a;...")->required();
  c->add_option("--convention", args->convention, doc["convention"])->capture_default_str();
  c->add_option("-o,--output", args->out, doc["out"])->required();
  c->add_option("--name", args->name, doc["name"]);
  c->add_option("--gravity", args->spec.gravity, doc["gravity"])->capture_default_str();
  c->add_option("--source", args->spec.source, doc["source"]);
  auto run = [args] {
    ChainSpec spec = args->spec;
    spec.links = parse_links(args->links);
    spec.convention = parse_convention(args->convention);
    spec.name = args->name.empty() ? std::filesystem::path(args->out).stem().string() : args->name;
    make_chain_model(spec, args->out);
    std::fprintf(stderr, "genmodel: wrote %s (%zu links, %s convention)\n", args->out.c_str(),
                 spec.links.size(), to_string(spec.convention));
    return kExitOk;
  };
  return {run, {{"out", "-o"}}};
}

}  // namespace gymsim::tools
