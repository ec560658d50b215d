// ricochet init: a new state file.
#include "commands.hpp"
#include "ricochet/generate/lattice.hpp"
#include "ricochet/generate/dsmc.hpp"
#include "options.hpp"

#include "ricochet/errors.hpp"
#include "ricochet/internal/diagnostics.hpp"
#include "ricochet/internal/state_file.hpp"
#include "ricochet/text_util.hpp"

#include <algorithm>

namespace ricochet::cli {

namespace {

std::array<int, 3> parseCells(const std::string& text) {
    auto parts = split(text, ',');
    if (parts.size() != 3) throw InputError("--cells '" + text + "': expected NX,NY,NZ (three integers)");
    std::array<int, 3> cells{};
    for (int a = 0; a < 3; ++a) {
        long long n = parseInteger(parts[a], "--cells");
        if (n < 1 || n > 100000) throw InputError("--cells '" + text + "': each count must be between 1 and 100000");
        cells[a] = int(n);
    }
    return cells;
}

/// "NAME:MASS:DIAMETER:FRACTION,..." for mixtures.
std::vector<SpeciesFraction> parseSpecies(const std::string& text) {
    std::vector<SpeciesFraction> out;
    for (const auto& item : split(text, ',')) {
        auto f = split(item, ':');
        if (f.size() != 4 || f[0].empty())
            throw InputError("--species '" + item + "': expected NAME:MASS:DIAMETER:FRACTION");
        out.push_back({Species{f[0], parseDouble(f[1], "--species mass"), parseDouble(f[2], "--species diameter")},
                       parseDouble(f[3], "--species fraction")});
    }
    return out;
}

/// The interaction the options name in place of HardSphere, as a plugin spec ("" for HardSphere), and the
/// output that goes with it ("" for none).
struct InteractionChoice {
    std::string interaction, output;
};

/// --rough BETA[:name=value,...], --square-well LAMBDA:EPSILON[,LAMBDA:EPSILON...], --interaction SPEC.
InteractionChoice chooseInteraction(const po::variables_map& vm, double alpha) {
    const int named = int(vm.count("rough")) + int(vm.count("square-well")) + int(vm.count("interaction"));
    if (named > 1) throw InputError("--rough, --square-well and --interaction exclude each other");
    InteractionChoice choice;
    if (vm.count("rough")) {
        const std::string text = vm["rough"].as<std::string>();
        const auto colon = text.find(':');
        const double beta = parseDouble(text.substr(0, colon), "--rough");
        if (!(beta >= -1 && beta <= 1))
            throw InputError("--rough " + text + ": the tangential restitution beta must be in [-1, 1]");
        choice.interaction = "RoughHardSphere:alpha=" + formatDouble(alpha) + ",beta=" + formatDouble(beta);
        if (colon != std::string::npos) choice.interaction += "," + text.substr(colon + 1);
        choice.output = "Rotation";
    } else if (vm.count("square-well")) {
        const std::string text = vm["square-well"].as<std::string>();
        if (alpha != 1) throw InputError("--square-well: the steps conserve energy (no --alpha)");
        std::string steps = text;  // a spec's attributes are separated by commas, SquareWell's steps by spaces
        std::replace(steps.begin(), steps.end(), ',', ' ');
        choice.interaction = "SquareWell:steps=" + steps;
        choice.output = "Wells";
    } else if (vm.count("interaction")) {
        choice.interaction = vm["interaction"].as<std::string>();
    }
    return choice;
}

/// "DELTA[:DISTRIBUTION]".
void parsePolydispersity(const std::string& text, LatticeSpec& spec) {
    const auto colon = text.find(':');
    spec.polydispersity = parseDouble(text.substr(0, colon), "--polydispersity");
    if (colon != std::string::npos) spec.distribution = text.substr(colon + 1);
}

Vec3 parseGravity(const std::string& text) {
    auto parts = split(text, ',');
    if (parts.size() != 3) throw InputError("--gravity '" + text + "': expected GX,GY,GZ (three numbers)");
    Vec3 g;
    for (int a = 0; a < 3; ++a) g[a] = parseDouble(parts[std::size_t(a)], "--gravity");
    return g;
}

}  // namespace

int init(const std::vector<std::string>& args) {
    po::options_description options("options");
    options.add_options()("help,h", "show this help")("cells", po::value<std::string>()->default_value("7,7,7"),
                                                      "FCC unit cells NX,NY,NZ (N = 4 NX NY NZ)")(
        "dsmc", "DSMC of the Enskog equation instead of MD: velocity samples, EnskogDSMC system event")(
        "random",
        "place the particles at random without overlaps instead of on the FCC sites (same box and N; "
        "packing fraction up to 0.3)")("samples", po::value<std::uint64_t>()->default_value(1372),
                                       "with --dsmc: number of velocity samples N")(
        "density", po::value<double>()->default_value(0.5), "number density n sigma^3 (sets the box)")(
        "alpha", po::value<double>()->default_value(1.0), "coefficient of restitution in [0, 1]")(
        "shear-rate", po::value<double>()->default_value(0.0),
        "strain rate > 0: Lees-Edwards boundary (flow x, gradient y), SLLOD dynamics, Shear output")(
        "temperature", po::value<double>()->default_value(1.0), "initial temperature kT")(
        "mass", po::value<double>()->default_value(1.0), "particle mass")(
        "diameter", po::value<double>()->default_value(1.0), "particle diameter sigma")(
        "species", po::value<std::string>(), "mixture NAME:MASS:DIAMETER:FRACTION,... (replaces --mass/--diameter)")(
        "polydispersity", po::value<std::string>(),
        "DELTA[:uniform|gaussian|lognormal]: every particle its own diameter, mean --diameter, relative standard "
        "deviation DELTA <= 0.3 (default distribution uniform; gaussian is truncated at 3 standard deviations)")(
        "seed", po::value<long long>()->default_value(1), "random seed (velocities, and any later randomness)")(
        "walls", po::value<std::string>(),
        "hard walls AXES[:name=value,...] at 0 and W across the axes named (e.g. z, xz:alpha=0.8, "
        "z:amplitude=0.1,frequency=5 for a vibrating floor, the wall at 0 of the last axis); the density is "
        "that between the walls (doc/scenes.md)")(
        "gravity", po::value<std::string>(), "constant acceleration GX,GY,GZ (Gravity dynamics), along walled axes")(
        "neighbourhood", po::value<std::string>()->default_value("auto"),
        "TYPE[:name=value,...] that finds collision partners; auto: NeighbourList for periodic boxes at "
        "n sigma^3 >= 0.75 (0.7 from N = 32 000, 0.6 from 10^6 particles), CellList otherwise, with stencils=true from "
        "n sigma^3 = 0.35 up (0.6 under shear)")(
        "rough", po::value<std::string>(),
        "BETA[:kappa=K,rotational_temperature=T]: rough spheres (RoughHardSphere) with tangential restitution "
        "BETA in [-1, 1] (-1 smooth, 1 perfectly rough), moment of inertia kappa m sigma^2/4 (kappa = 0.4), and "
        "the Rotation output")(
        "square-well", po::value<std::string>(),
        "LAMBDA:EPSILON[,LAMBDA:EPSILON...]: square-well (or stepped) potential (SquareWell): a step of depth "
        "EPSILON at LAMBDA sigma each, and the Wells output")(
        "interaction", po::value<std::string>(), "TYPE[:name=value,...]: the interaction in place of HardSphere")(
        "add-output", po::value<std::vector<std::string>>()->composing(),
        "add an output plugin TYPE[:name=value,...] besides the default one (repeatable)")(
        "add-system-event", po::value<std::vector<std::string>>()->composing(),
        "add a system event TYPE[:name=value,...], e.g. WhiteNoise:strength=1 or Andersen:temperature=1 (repeatable)")(
        "output,o", po::value<std::string>()->required(), "state file to write (.xml.gz, or .xml uncompressed)");
    po::variables_map vm;
    if (auto status = parseOptions("init", "-o FILE [options]", options, {}, args, vm)) return *status;

    LatticeSpec spec;
    std::unique_ptr<System> system;
    try {
        if (vm["seed"].as<long long>() < 0) throw InputError("--seed: must be non-negative");
        if (vm.count("dsmc")) {
            if (vm.count("species") || !vm["cells"].defaulted() || vm.count("random") || vm.count("polydispersity") ||
                vm.count("walls") || vm.count("gravity"))
                throw InputError(
                    "--dsmc: single species, no lattice, no positions, no walls or gravity (use --samples, --mass, "
                    "--diameter)");
            DsmcSpec dsmc;
            dsmc.samples = std::size_t(vm["samples"].as<std::uint64_t>());
            dsmc.density = vm["density"].as<double>();
            dsmc.alpha = spec.alpha = vm["alpha"].as<double>();
            dsmc.temperature = vm["temperature"].as<double>();
            dsmc.shearRate = vm["shear-rate"].as<double>();
            dsmc.seed = std::uint64_t(vm["seed"].as<long long>());
            dsmc.species = Species{"A", vm["mass"].as<double>(), vm["diameter"].as<double>()};
            system = makeDsmcState(dsmc);
        } else if (!vm["samples"].defaulted()) {
            throw InputError("--samples is for DSMC states: add --dsmc");
        } else {
            spec.cells = parseCells(vm["cells"].as<std::string>());
            spec.density = vm["density"].as<double>();
            spec.alpha = vm["alpha"].as<double>();
            spec.temperature = vm["temperature"].as<double>();
            spec.shearRate = vm["shear-rate"].as<double>();
            spec.seed = std::uint64_t(vm["seed"].as<long long>());
            spec.neighbourhood = vm["neighbourhood"].as<std::string>();
            spec.random = vm.count("random") > 0;
            if (vm.count("polydispersity")) parsePolydispersity(vm["polydispersity"].as<std::string>(), spec);
            if (vm.count("walls")) spec.walls = vm["walls"].as<std::string>();
            if (vm.count("gravity")) spec.gravity = parseGravity(vm["gravity"].as<std::string>());
            if (vm.count("species")) spec.species = parseSpecies(vm["species"].as<std::string>());
            else spec.species = {{Species{"A", vm["mass"].as<double>(), vm["diameter"].as<double>()}, 1.0}};
            system = makeLatticeState(spec);
        }
        const InteractionChoice choice = chooseInteraction(vm, spec.alpha);
        if (!choice.interaction.empty()) {
            if (vm.count("dsmc"))
                throw InputError("--dsmc keeps its own collisions: no --rough, --square-well or --interaction");
            addPluginSpec(*system, "Interaction", choice.interaction);
        }
        if (!choice.output.empty()) addPluginSpec(*system, "Output", choice.output);
        if (vm.count("add-output"))
            for (const auto& item : vm["add-output"].as<std::vector<std::string>>())
                addPluginSpec(*system, "Output", item);
        if (vm.count("add-system-event"))
            for (const auto& item : vm["add-system-event"].as<std::vector<std::string>>())
                addPluginSpec(*system, "SystemEvent", item);
        // Options valid one by one may not run together (gravity with an interaction on straight lines).
        if (const auto problems = runProblems(*system); !problems.empty()) throw InputError(problems.front());
    } catch (const InputError& e) {
        std::fprintf(stderr, "ricochet init: %s\n", e.what());
        return kUsage;
    }
    const std::string output = vm["output"].as<std::string>();
    saveState(*system, output);
    const Vec3 L = system->boundary->length();
    // Between walls, the density is that of the space between them, which the box exceeds (doc/scenes.md).
    const double density = system->locals.empty() ? system->numberDensity() : spec.density;
    std::printf("wrote %s: N = %zu, box %.6g x %.6g x %.6g, n sigma^3 = %s%s, alpha = %s\n", output.c_str(),
                system->size(), L.x(), L.y(), L.z(), formatReadable(density).c_str(),
                system->locals.empty() ? "" : " between the walls", formatReadable(spec.alpha).c_str());
    return kOk;
}

}  // namespace ricochet::cli
