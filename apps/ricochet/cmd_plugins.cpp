// ricochet plugins: every registered plugin with its parameters (from the plugins' own descriptions).
#include "commands.hpp"
#include "options.hpp"

#include "ricochet/plugin.hpp"
#include "ricochet/registry.hpp"
#include "ricochet/text_util.hpp"

#include <cstdio>

namespace ricochet::cli {

namespace {
template <class Kind>
void list(const char* kind) {
    std::printf("%s\n", kind);
    for (const auto& [name, entry] : Registry<Kind>::instance().entries()) {
        const PluginSchema& s = *entry.schema;
        std::printf("  %-16s %s [%s]\n", name.c_str(), s.doc().c_str(), entry.origin.c_str());
        for (const auto& p : s.params()) {
            std::string range;
            if (std::isfinite(p.min) || std::isfinite(p.max))
                range = " in [" + (std::isfinite(p.min) ? formatDouble(p.min) : "-inf") + ", " +
                        (std::isfinite(p.max) ? formatDouble(p.max) : "inf") + "]";
            std::printf("      %-18s %s%s%s, %s: %s\n", p.name.c_str(), toString(p.type),
                        p.unit.empty() ? "" : (" (" + p.unit + ")").c_str(), range.c_str(),
                        p.required() ? "required" : ("default " + p.defaultValue).c_str(), p.doc.c_str());
        }
    }
}
}  // namespace

int plugins(const std::vector<std::string>& args) {
    po::options_description options("options");
    options.add_options()("help,h", "show this help");
    po::variables_map vm;
    if (auto status = parseOptions("plugins", "", options, {}, args, vm)) return *status;
    list<Dynamics>("Dynamics");
    list<Boundary>("Boundary");
    list<Interaction>("Interaction");
    list<Neighbourhood>("Neighbourhood");
    list<SystemEvent>("SystemEvent");
    list<Output>("Output");
    return kOk;
}

}  // namespace ricochet::cli
