// ricochet edit: modify a saved state and write a new one, keeping everything else exactly.
//
// Plugin edits (--set, --add-plugin, --remove-plugin) are made on the XML tree and then validated by
// loading it; physical edits (--rescale-temperature, --density, ...) are made on the loaded state. The result
// is written only if everything succeeded, atomically, so a failed edit never costs the input.
#include "commands.hpp"
#include "generate.hpp"
#include "options.hpp"

#include "ricochet/diagnostics.hpp"
#include "ricochet/registry.hpp"
#include "ricochet/state_file.hpp"
#include "ricochet/text_util.hpp"

#include <cmath>
#include <cstdio>

namespace ricochet::cli {

namespace {

const std::vector<std::string> kSingleKinds{"Boundary", "Dynamics", "Interaction", "Neighbourhood"};
const std::vector<std::string> kListKinds{"Output", "SystemEvent"};

std::string listElement(const std::string& kind) { return kind == "Output" ? "Outputs" : "SystemEvents"; }

const PluginSchema* schemaOf(const std::string& kind, const std::string& type) {
    auto lookup = [&](auto& registry) -> const PluginSchema* {
        auto* e = registry.find(type);
        return e ? e->schema : nullptr;
    };
    if (kind == "Boundary") return lookup(Registry<Boundary>::instance());
    if (kind == "Dynamics") return lookup(Registry<Dynamics>::instance());
    if (kind == "Interaction") return lookup(Registry<Interaction>::instance());
    if (kind == "Neighbourhood") return lookup(Registry<Neighbourhood>::instance());
    if (kind == "Output") return lookup(Registry<Output>::instance());
    if (kind == "SystemEvent") return lookup(Registry<SystemEvent>::instance());
    return nullptr;
}

std::string kindOfType(const std::string& type) {
    std::vector<std::string> kinds;
    for (const auto& k : kSingleKinds) if (schemaOf(k, type)) kinds.push_back(k);
    for (const auto& k : kListKinds) if (schemaOf(k, type)) kinds.push_back(k);
    if (kinds.empty()) {
        std::vector<std::string> all;
        for (auto& [n, e] : Registry<Boundary>::instance().entries()) all.push_back(n);
        for (auto& [n, e] : Registry<Dynamics>::instance().entries()) all.push_back(n);
        for (auto& [n, e] : Registry<Interaction>::instance().entries()) all.push_back(n);
        for (auto& [n, e] : Registry<Neighbourhood>::instance().entries()) all.push_back(n);
        for (auto& [n, e] : Registry<Output>::instance().entries()) all.push_back(n);
        for (auto& [n, e] : Registry<SystemEvent>::instance().entries()) all.push_back(n);
        throw InputError("no plugin of type '" + type + "' (did you mean '" + nearest(type, all) + "'? see 'ricochet plugins')");
    }
    return kinds.front();
}

/// An output's section of the results: its name, by default its type.
std::string sectionOf(const ptree& element) {
    const std::string type = element.get<std::string>("<xmlattr>.type", "");
    return element.get<std::string>("<xmlattr>.name", type);
}

/// Finds the element a --set path names: KIND (single kinds), KIND[TYPE] or KIND[k] (outputs, system
/// events), Species[k].
ptree& selectElement(ptree& root, const std::string& selector, const std::string& path) {
    std::string kind = selector, index;
    if (auto open = selector.find('['); open != std::string::npos) {
        if (selector.back() != ']') throw InputError("--set " + path + ": unbalanced '['");
        kind = selector.substr(0, open);
        index = selector.substr(open + 1, selector.size() - open - 2);
    }
    if (std::find(kSingleKinds.begin(), kSingleKinds.end(), kind) != kSingleKinds.end()) {
        auto e = root.get_child_optional(kind);
        if (!e) throw InputError("--set " + path + ": the state has no <" + kind + ">");
        return *e;
    }
    const bool isList = std::find(kListKinds.begin(), kListKinds.end(), kind) != kListKinds.end();
    if (!isList && kind != "Species")
        throw InputError("--set " + path + ": '" + kind + "' is not Boundary, Dynamics, Interaction, Neighbourhood, "
                         "Output[...], SystemEvent[...] or Species[...]");
    ptree& list = root.get_child(kind == "Species" ? "SpeciesList" : listElement(kind));
    std::vector<ptree*> items;
    for (auto& [name, child] : list)
        if (name != "<xmlattr>") items.push_back(&child);
    if (index.empty() && items.size() == 1) return *items.front();
    if (index.empty()) throw InputError("--set " + path + ": there are " + std::to_string(items.size()) + " " + kind +
                                        " elements; say which, e.g. " + kind + "[0] or " + kind + "[TypeName]");
    if (std::isdigit(static_cast<unsigned char>(index[0]))) {
        std::size_t k = std::size_t(parseInteger(index, "--set " + path));
        if (k >= items.size()) throw InputError("--set " + path + ": there are only " + std::to_string(items.size()) + " " + kind + " elements");
        return *items[k];
    }
    // An output is found by its results section first (two of one type differ only there), then by type.
    for (ptree* item : items)
        if (sectionOf(*item) == index) return *item;
    for (ptree* item : items)
        if (item->get<std::string>("<xmlattr>.type", "") == index) return *item;
    throw InputError("--set " + path + ": no " + kind + " of type or name '" + index + "'");
}

void applySet(ptree& root, const std::string& assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos) throw InputError("--set '" + assignment + "': expected PATH=VALUE");
    const std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
    const auto dot = path.rfind('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == path.size())
        throw InputError("--set '" + assignment + "': PATH is ELEMENT.parameter, e.g. Interaction.alpha");
    const std::string selector = path.substr(0, dot), parameter = path.substr(dot + 1);
    ptree& element = selectElement(root, selector, path);
    std::string kind = selector.substr(0, selector.find('['));
    if (kind == "Species") {
        if (parameter != "mass" && parameter != "diameter" && parameter != "name")
            throw InputError("--set " + path + ": a species has name, mass and diameter");
    } else {
        const std::string type = element.get<std::string>("<xmlattr>.type", "");
        const PluginSchema* schema = schemaOf(kind, type);
        if (schema && !schema->find(parameter)) {
            std::vector<std::string> known;
            for (const auto& p : schema->params()) known.push_back(p.name);
            throw InputError("--set " + path + ": " + type + " has no parameter '" + parameter + "' (parameters: " +
                             (known.empty() ? std::string("none") : join(known, ", ")) + ")");
        }
    }
    element.put("<xmlattr>." + parameter, value);
}

void applyAdd(ptree& root, const std::string& spec, const System& before) {
    const std::string type = spec.substr(0, spec.find(':'));
    const std::string kind = kindOfType(type);
    ptree element;
    element.put("<xmlattr>.type", type);
    if (auto colon = spec.find(':'); colon != std::string::npos && colon + 1 < spec.size())
        for (const auto& item : split(spec.substr(colon + 1), ',')) {
            auto eq = item.find('=');
            if (eq == std::string::npos || eq == 0) throw InputError("--add-plugin '" + spec + "': expected TYPE:name=value,...");
            element.put("<xmlattr>." + item.substr(0, eq), item.substr(eq + 1));
        }
    if (kind == "Boundary") {  // a new boundary keeps the box unless told otherwise
        const Vec3 L = before.boundary->length();
        for (int a = 0; a < 3; ++a) {
            std::string name = std::string("l") + "xyz"[a];
            if (!element.get_optional<std::string>("<xmlattr>." + name)) element.put("<xmlattr>." + name, formatDouble(L[a]));
        }
    }
    if (std::find(kSingleKinds.begin(), kSingleKinds.end(), kind) != kSingleKinds.end()) {
        root.get_child(kind) = element;
    } else {
        root.get_child(listElement(kind)).add_child(kind, element);
    }
}

/// Removes the first output or system event whose section (outputs) or type is `which`; false if none.
bool removeFirst(ptree& root, const std::string& which, bool bySection) {
    for (const auto& kind : kListKinds) {
        ptree& list = root.get_child(listElement(kind));
        for (auto it = list.begin(); it != list.end(); ++it)
            if (it->first == kind &&
                (bySection ? sectionOf(it->second) : it->second.get<std::string>("<xmlattr>.type", "")) == which) {
                list.erase(it);
                return true;
            }
    }
    return false;
}

void applyRemove(ptree& root, const std::string& type) {
    if (removeFirst(root, type, true) || removeFirst(root, type, false)) return;
    for (const auto& kind : kSingleKinds)
        if (root.get<std::string>(kind + ".<xmlattr>.type", "") == type)
            throw InputError("--remove-plugin " + type + ": a state needs a " + kind + "; replace it with --add-plugin instead");
    throw InputError("--remove-plugin " + type + ": the state has no output or system event of that type or name");
}

void scaleDensity(System& sys, double density) {
    if (!(density > 0)) throw InputError("--density " + formatDouble(density) + ": must be positive");
    const double factor = std::cbrt(sys.numberDensity() / density);
    for (auto& p : sys.particles) p.r *= factor;
    ptree tree = stateToTree(sys);
    ptree& boundary = tree.get_child("Ricochet.Boundary");
    for (const char* name : {"lx", "ly", "lz"})
        boundary.put(std::string("<xmlattr>.") + name, formatDouble(factor * boundary.get<double>(std::string("<xmlattr>.") + name)));
    addPluginFromTree(sys, "Boundary", boundary, "--density: ");
    const auto overlaps = findOverlaps(sys, 1e-9, 1);
    if (!overlaps.empty())
        throw InputError("--density " + formatDouble(density) + ": scaling would make particles " + std::to_string(overlaps[0].i) +
                         " and " + std::to_string(overlaps[0].j) + " overlap by " + formatDouble(overlaps[0].depth) +
                         "; compress gradually (e.g. by running with a growing diameter) instead");
}

}  // namespace

/// Drops the saved events and the neighbourhood rows that go with them.
void forgetSavedEvents(ptree& tree) {
    auto root = tree.get_child_optional("Ricochet");
    if (!root) return;  // (the load names what is missing)
    root->erase("Events");
    if (auto neighbourhood = root->get_child_optional("Neighbourhood"))
        for (const char* saved : {"Cells", "Centres"}) neighbourhood->erase(saved);
}

/// Whether --reset-statistics is the only edit asked for.
bool onlyResetsStatistics(const po::variables_map& vm) {
    if (!vm.count("reset-statistics")) return false;
    for (const char* edit : {"set", "add-plugin", "remove-plugin", "rescale-temperature", "zero-momentum", "density", "seed",
                             "reset-time", "forget-events"})
        if (vm.count(edit)) return false;
    return true;
}

int edit(const std::vector<std::string>& args) {
    po::options_description options("options");
    options.add_options()
        ("help,h", "show this help")
        ("input", po::value<std::string>()->required(), "state file to edit (positional)")
        ("output,o", po::value<std::string>()->required(), "where to write the edited state (may be the input)")
        ("set", po::value<std::vector<std::string>>()->composing(),
         "PATH=VALUE: a plugin parameter, e.g. Interaction.alpha=0.5, Boundary.shear_rate=2, "
         "Output[Thermo].block_collisions=1000, Species[0].mass=2")
        ("add-plugin", po::value<std::vector<std::string>>()->composing(),
         "TYPE[:name=value,...]: add an output or system event, or replace the dynamics/boundary/interaction/neighbourhood")
        ("remove-plugin", po::value<std::vector<std::string>>()->composing(), "TYPE or NAME: remove an output (by name first) or system event")
        ("rescale-temperature", po::value<double>(), "rescale peculiar velocities to this temperature")
        ("zero-momentum", "remove the mean peculiar velocity")
        ("density", po::value<double>(), "scale box and positions to this number density (refused if it would overlap)")
        ("seed", po::value<std::uint64_t>(), "reseed the random generator")
        ("reset-statistics", "start every output's averages afresh; statistics are per run and no output keeps "
                             "averages in the state, so alone it writes the state exactly as it was, pending events included")
        ("reset-time", "set the simulated time to 0 (and the collision count)")
        ("forget-events", "drop the saved events and the neighbourhood's rows (<Cells>, <Centres>) before the state is "
                          "read, so that one whose saved rows are refused loads again; the next run predicts afresh");
    po::positional_options_description positional;
    positional.add("input", 1);
    po::variables_map vm;
    if (auto status = parseOptions("edit", "STATE -o OUT [edits]", options, positional, args, vm)) return *status;
    const std::string input = vm["input"].as<std::string>(), output = vm["output"].as<std::string>();
    auto strings = [&](const char* name) {
        return vm.count(name) ? vm[name].as<std::vector<std::string>>() : std::vector<std::string>{};
    };

    checkWritable(output);  // before any work: a missing folder is named at once
    LoadedTree loaded = loadTree(input);  // the rows stay in the file until they are read
    ptree& tree = loaded.tree;
    if (vm.count("forget-events")) forgetSavedEvents(tree);
    const auto before = stateFromTree(tree, input);
    if (onlyResetsStatistics(vm)) {
        saveState(*before, output);
        std::printf("statistics reset (averages are per run and start afresh with the next run); wrote %s unchanged\n",
                    output.c_str());
        return kOk;
    }
    ptree& root = tree.get_child("Ricochet");
    try {
        for (const auto& s : strings("set")) applySet(root, s);
        for (const auto& s : strings("remove-plugin")) applyRemove(root, s);
        for (const auto& s : strings("add-plugin")) applyAdd(root, s, *before);
    } catch (const InputError& e) {
        std::fprintf(stderr, "ricochet edit: %s\n", e.what());
        return kUsage;
    }
    forgetSavedEvents(tree);  // any edit invalidates predicted events (and the cells that go with them)
    std::unique_ptr<System> sys;
    try {
        sys = stateFromTree(tree, input + " (edited)");
    } catch (const InputError& e) {
        std::fprintf(stderr, "ricochet edit: %s; %s is not written\n", e.what(), output.c_str());
        return kUsage;
    }
    for (std::size_t i = 0; i < sys->size(); ++i) sys->particles[i].streamTo(sys->now);

    // Changing between sheared and unsheared dynamics: keep the peculiar velocities, change the profile.
    const double oldRate = before->dynamics->shearRate(), newRate = sys->dynamics->shearRate();
    if (oldRate != newRate) {
        const double Ly = sys->boundary->length().y();
        for (auto& p : sys->particles) p.v.x() += (newRate - oldRate) * (p.r.y() - 0.5 * Ly);
        std::printf("shear rate %s -> %s: streaming profile changed, peculiar velocities kept\n",
                    formatDouble(oldRate).c_str(), formatDouble(newRate).c_str());
    }
    try {
        if (vm.count("density")) scaleDensity(*sys, vm["density"].as<double>());
        if (vm.count("zero-momentum") || vm.count("rescale-temperature")) {
            const double T = vm.count("rescale-temperature") ? vm["rescale-temperature"].as<double>()
                                                             : sys->kineticTensor(sys->now).trace() / (3.0 * double(sys->size()));
            if (!(T > 0)) throw InputError("--rescale-temperature: must be positive");
            const double Ly = sys->boundary->length().y(), rate = sys->dynamics->shearRate();
            for (auto& p : sys->particles) p.v.x() -= rate * (p.r.y() - 0.5 * Ly);
            if (vm.count("zero-momentum")) thermalise(*sys, T);
            else {
                const double current = sys->kineticTensor(sys->now).trace() / (3.0 * double(sys->size()));
                for (auto& p : sys->particles) p.v *= std::sqrt(T / current);
            }
            for (auto& p : sys->particles) p.v.x() += rate * (p.r.y() - 0.5 * Ly);
        }
    } catch (const InputError& e) {
        std::fprintf(stderr, "ricochet edit: %s; %s is not written\n", e.what(), output.c_str());
        return kUsage;
    }
    if (vm.count("seed")) sys->reseed(vm["seed"].as<std::uint64_t>());
    if (vm.count("reset-time")) {
        sys->boundary->onRebase(sys->now);
        for (auto& p : sys->particles) p.t = 0;
        sys->now = 0;
        sys->timeOrigin = 0;
        sys->collisions = 0;
        sys->events = 0;
    }
    sys->pendingEvents.clear();
    saveState(*sys, output);
    std::printf("wrote %s\n", output.c_str());
    return kOk;
}

}  // namespace ricochet::cli
