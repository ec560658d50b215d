#include "ricochet/generate/lattice.hpp"

#include "ricochet/errors.hpp"
#include "ricochet/internal/state_file.hpp"
#include "ricochet/text_util.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

namespace ricochet {

void addPlugin(System& system, const std::string& kind, const std::string& type,
               const std::vector<std::pair<std::string, std::string>>& attributes) {
    ptree element;
    element.put("<xmlattr>.type", type);
    for (const auto& [name, value] : attributes) element.put("<xmlattr>." + name, value);
    addPluginFromTree(system, kind, element, "init: ");
}

std::string chooseNeighbourhood(double density, double shearRate, const Vec3& box, double maxDiameter) {
    // Measured (doc/performance.md, "Neighbourhoods, and how init chooses one"). Cells that keep their
    // candidates (stencils) beat plain cells where collisions outnumber cell crossings: from n = 0.35 up in a
    // periodic box, from n = 0.6 up under shear (the flow carries particles across cells). In a periodic box
    // they also beat neighbour lists (shell 0.6, given room for 3 list cells per side) up to a density that
    // falls as the system grows: lists read fewer lines from beyond the caches, and stencil rows, sized for
    // the longest, take more memory (386 against 256 B/particle at n = 0.7, N = 10^6).
    const std::string cells = "CellList", stencils = "CellList:stencils=true";
    if (shearRate != 0) return density >= 0.6 ? stencils : cells;
    if (density < 0.35) return cells;
    const bool roomy = box.minCoeff() >= 3 * (maxDiameter + 0.6) * (1 + 1e-6);
    const double particles = density * box.prod();
    const double listsFrom = particles >= 1e6 ? 0.6 : particles >= 32000 ? 0.7 : 0.75;
    return density < listsFrom || !roomy ? stencils : "NeighbourList";
}

void addPluginSpec(System& system, const std::string& kind, const std::string& spec) {
    const auto colon = spec.find(':');
    const std::string type = spec.substr(0, colon);
    std::vector<std::pair<std::string, std::string>> attributes;
    if (colon != std::string::npos && colon + 1 < spec.size())
        for (const auto& item : split(spec.substr(colon + 1), ',')) {
            const auto eq = item.find('=');
            if (eq == std::string::npos || eq == 0)
                throw InputError("'" + spec + "': expected TYPE:name=value,name=value (at '" + item + "')");
            attributes.emplace_back(item.substr(0, eq), item.substr(eq + 1));
        }
    ptree element;
    element.put("<xmlattr>.type", type);
    for (const auto& [name, value] : attributes) element.put("<xmlattr>." + name, value);
    try {
        addPluginFromTree(system, kind, element, "'" + spec + "': ");
    } catch (const InputError& e) {  // the spec came from the command line
        throw UsageError(e.what());
    }
}

void thermalise(System& sys, double temperature) {
    Vec3 momentum = Vec3::Zero();
    double totalMass = 0;
    for (const auto& p : sys.particles) {
        momentum += sys.species[p.species].mass * p.v;
        totalMass += sys.species[p.species].mass;
    }
    const Vec3 drift = momentum / totalMass;
    double twiceKinetic = 0;
    for (auto& p : sys.particles) {
        p.v -= drift;
        twiceKinetic += sys.species[p.species].mass * p.v.squaredNorm();
    }
    const double current = twiceKinetic / (3.0 * double(sys.size()));
    if (!(current > 0)) return;
    const double scale = std::sqrt(temperature / current);
    for (auto& p : sys.particles) p.v *= scale;
}

std::vector<double> drawDiameters(std::size_t n, double mean, double delta, const std::string& distribution,
                                  std::mt19937_64& rng) {
    std::vector<double> d(n);
    if (distribution == "uniform") {  // width sqrt(12) delta
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (double& x : d) x = mean * (1 + std::sqrt(3.0) * delta * u(rng));
    } else if (distribution == "gaussian") {
        // Truncation at |z| = 3 narrows a normal distribution to sqrt(1 - 6 phi(3) / (2 Phi(3) - 1)) = 0.98658 of
        // its width; the draw is widened by as much, so that the relative standard deviation is delta.
        const double density3 = std::exp(-4.5) / std::sqrt(2 * M_PI), inside = std::erf(3 / std::sqrt(2.0));
        const double narrowing = std::sqrt(1 - 6 * density3 / inside);
        std::normal_distribution<double> z(0.0, 1.0);
        for (double& x : d) {
            double draw = 0;
            do draw = z(rng);
            while (std::fabs(draw) > 3);
            x = mean * (1 + delta / narrowing * draw);
        }
    } else if (distribution == "lognormal") {  // ln d normal, with mean and relative deviation as asked
        const double s2 = std::log1p(delta * delta);
        std::normal_distribution<double> z(-0.5 * s2, std::sqrt(s2));
        for (double& x : d) x = mean * std::exp(z(rng));
    } else {
        throw InputError("--polydispersity: distribution '" + distribution +
                         "': expected uniform, gaussian or lognormal");
    }
    return d;
}

namespace {

std::string formatFixed(double x, int digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*g", digits, x);
    return text;
}

/// Places the particles (their species set) uniformly at random in the periodic box L, each at contact
/// distance or more from those before it (minimum image), through a grid of cells at least one largest
/// diameter wide: O(1) per attempt. Throws InputError if a particle finds no place.
void placeAtRandom(System& sys, const Vec3& L, double maxDiameter) {
    std::array<int, 3> cells{};
    for (int a = 0; a < 3; ++a) cells[a] = std::max(1, int(std::floor(L[a] / maxDiameter)));
    const std::size_t cellCount = std::size_t(cells[0]) * std::size_t(cells[1]) * std::size_t(cells[2]);
    std::vector<std::vector<std::uint32_t>> members(cellCount);
    auto cellOf = [&](const Vec3& r, int a) { return std::min(cells[a] - 1, int(r[a] / L[a] * cells[a])); };
    auto index = [&](int x, int y, int z) {
        auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
        return (std::size_t(wrap(z, cells[2])) * cells[1] + wrap(y, cells[1])) * cells[0] + wrap(x, cells[0]);
    };
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    constexpr int kAttempts = 100000;
    for (std::uint32_t i = 0; i < sys.particles.size(); ++i) {
        Particle& p = sys.particles[i];
        const double di = sys.diameter(i);
        bool placed = false;
        for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
            const Vec3 r(uniform(sys.rng) * L.x(), uniform(sys.rng) * L.y(), uniform(sys.rng) * L.z());
            const int cx = cellOf(r, 0), cy = cellOf(r, 1), cz = cellOf(r, 2);
            placed = true;
            for (int dz = -1; dz <= 1 && placed; ++dz)
                for (int dy = -1; dy <= 1 && placed; ++dy)
                    for (int dx = -1; dx <= 1 && placed; ++dx)
                        for (std::uint32_t j : members[index(cx + dx, cy + dy, cz + dz)]) {
                            Vec3 d = r - sys.particles[j].r;
                            for (int a = 0; a < 3; ++a) d[a] -= L[a] * std::round(d[a] / L[a]);
                            const double contact = 0.5 * (di + sys.diameter(j));
                            if (d.squaredNorm() < contact * contact) {
                                placed = false;
                                break;
                            }
                        }
            if (placed) {
                p.r = r;
                members[index(cx, cy, cz)].push_back(i);
            }
        }
        if (!placed)
            throw InputError("--random: particle " + std::to_string(i) + " found no place without overlap in " +
                             std::to_string(kAttempts) + " attempts; start from the lattice (without --random)");
    }
}

/// The walls of a LatticeSpec: the walled axes and the Walls plugin's other attributes.
struct WallSpec {
    bool walled[3] = {false, false, false};
    int last = -1;  ///< the last axis named: the one whose wall at 0 vibrates, if one does
    std::vector<std::pair<std::string, std::string>> attributes;
    double amplitude = 0;
    bool any() const { return last >= 0; }
};

WallSpec parseWalls(const std::string& text) {
    WallSpec walls;
    if (text.empty()) return walls;
    const auto colon = text.find(':');
    const std::string axes = text.substr(0, colon);
    if (axes.empty())
        throw InputError("--walls '" + text + "': expected AXES[:name=value,...], e.g. z or xz:alpha=0.8");
    for (char c : axes) {
        if (c < 'x' || c > 'z' || walls.walled[c - 'x'])
            throw InputError("--walls '" + text + "': the axes are x, y and z, each at most once (at '" +
                             std::string(1, c) + "')");
        walls.walled[c - 'x'] = true;
        walls.last = c - 'x';
    }
    if (colon != std::string::npos && colon + 1 < text.size())
        for (const auto& item : split(text.substr(colon + 1), ',')) {
            const auto eq = item.find('=');
            const std::string name = item.substr(0, eq);
            if (eq == std::string::npos || eq == 0)
                throw InputError("--walls '" + text + "': expected name=value after the axes (at '" + item + "')");
            if (name.rfind("width_", 0) == 0 || name == "vibrate")
                throw InputError("--walls '" + text + "': " + name + " follows from the axes and the lattice");
            walls.attributes.emplace_back(name, item.substr(eq + 1));
            if (name == "amplitude") walls.amplitude = parseDouble(item.substr(eq + 1), "--walls amplitude");
        }
    for (const auto& [name, value] : walls.attributes)
        if (name == "amplitude" || name == "frequency") {
            walls.attributes.emplace_back("vibrate", std::string(1, char('x' + walls.last)));
            break;
        }
    return walls;
}

/// Moves the lattice's coordinates along each walled axis from [0, W] into the room between the walls,
/// [floor + R, W - R] (R the largest radius, floor the highest the wall at 0 rises to), and refuses a lattice
/// too dense for that.
void fitBetweenWalls(System& sys, const WallSpec& walls, const Vec3& W, double spacing, double maxDiameter) {
    for (int a = 0; a < 3; ++a) {
        if (!walls.walled[a]) continue;
        const double floor = a == walls.last ? 2 * walls.amplitude : 0.0, radius = 0.5 * maxDiameter;
        const double room = W[a] - floor - maxDiameter, squeeze = room / W[a];
        // Nearest FCC neighbours are (a/2)(1, 1, 0) apart: squeezed along one axis, (a/2) sqrt(1 + k^2).
        if (!(room > 0) || 0.5 * spacing * std::sqrt(1 + squeeze * squeeze) < maxDiameter * (1 + 1e-12))
            throw InputError("--walls: the lattice is too dense to fit between the walls across " +
                             std::string(1, "xyz"[a]) + " (W = " + formatDouble(W[a]) +
                             "); use more cells across it or a lower density");
        for (auto& p : sys.particles) p.r[a] = floor + radius + p.r[a] * squeeze;
    }
}

}  // namespace

std::unique_ptr<System> makeLatticeState(const LatticeSpec& spec) {
    for (int a = 0; a < 3; ++a)
        if (spec.cells[a] < 1) throw InputError("--cells: each count must be at least 1");
    if (!(spec.density > 0)) throw InputError("--density " + formatDouble(spec.density) + ": must be positive");
    if (!(spec.temperature > 0))
        throw InputError("--temperature " + formatDouble(spec.temperature) + ": must be positive");
    if (!(spec.alpha >= 0 && spec.alpha <= 1))
        throw InputError("--alpha " + formatDouble(spec.alpha) + ": must be in [0, 1]");
    if (!(spec.shearRate >= 0)) throw InputError("--shear-rate " + formatDouble(spec.shearRate) + ": must be >= 0");

    auto system = std::make_unique<System>();
    System& sys = *system;
    double fractionSum = 0, maxDiameter = 0;
    for (const auto& s : spec.species) {
        if (!(s.species.mass > 0)) throw InputError("species " + s.species.name + ": mass must be positive");
        if (!(s.species.diameter > 0)) throw InputError("species " + s.species.name + ": diameter must be positive");
        if (!(s.fraction > 0)) throw InputError("species " + s.species.name + ": fraction must be positive");
        sys.species.push_back(s.species);
        fractionSum += s.fraction;
        maxDiameter = std::max(maxDiameter, s.species.diameter);
    }
    const std::size_t n = 4 * std::size_t(spec.cells[0]) * spec.cells[1] * spec.cells[2];
    sys.reseed(spec.seed);
    if (spec.polydispersity != 0) {
        if (!(spec.polydispersity > 0 && spec.polydispersity <= kMaxPolydispersity))
            throw InputError("--polydispersity " + formatDouble(spec.polydispersity) + ": must be in (0, " +
                             formatReadable(kMaxPolydispersity) + "]");
        if (spec.species.size() != 1)
            throw InputError("--polydispersity: one species only (its diameter is the mean), not with --species");
        sys.diameters =
            drawDiameters(n, spec.species[0].species.diameter, spec.polydispersity, spec.distribution, sys.rng);
        maxDiameter = *std::max_element(sys.diameters.begin(), sys.diameters.end());
        if (!(*std::min_element(sys.diameters.begin(), sys.diameters.end()) > 0))
            throw InputError("--polydispersity " + formatDouble(spec.polydispersity) + ":" + spec.distribution +
                             ": a diameter came out non-positive");
    }
    const double a = std::cbrt(4.0 / spec.density);  // FCC: 4 particles per cubic unit cell
    if (!spec.random && a / std::sqrt(2.0) < maxDiameter)
        throw InputError("--density " + formatDouble(spec.density) + ": too dense for an FCC start with diameter " +
                         formatDouble(maxDiameter) + " (nearest-neighbour distance " +
                         formatDouble(a / std::sqrt(2.0)) + ")");
    const WallSpec walls = parseWalls(spec.walls);
    if (walls.any() && spec.shearRate > 0)
        throw InputError("--walls: not with --shear-rate (a sheared box has no walls)");
    for (int k = 0; k < 3; ++k)
        if (spec.gravity[k] != 0 && !walls.walled[k])
            throw InputError("--gravity: a component along " + std::string(1, "xyz"[k]) +
                             ", a periodic axis: particles would fall for ever; add walls across it (--walls " +
                             std::string(1, "xyz"[k]) + ")");
    if (!spec.gravity.allFinite()) throw InputError("--gravity: the components must be finite");
    const Vec3 W(spec.cells[0] * a, spec.cells[1] * a, spec.cells[2] * a);  // the room the density is of
    Vec3 L = W;
    for (int k = 0; k < 3; ++k)
        if (walls.walled[k]) L[k] = W[k] + maxDiameter;

    // Species by stratified assignment: species k gets round(fraction_k * N) particles, shuffled.
    std::vector<std::uint32_t> speciesOf;
    for (std::size_t k = 0; k < spec.species.size(); ++k) {
        std::size_t target = k + 1 == spec.species.size()
                                 ? n - speciesOf.size()
                                 : std::size_t(std::llround(spec.species[k].fraction / fractionSum * double(n)));
        speciesOf.insert(speciesOf.end(), std::min(target, n - speciesOf.size()), std::uint32_t(k));
    }
    std::shuffle(speciesOf.begin(), speciesOf.end(), sys.rng);

    const double basis[4][3] = {{0.25, 0.25, 0.25}, {0.75, 0.75, 0.25}, {0.75, 0.25, 0.75}, {0.25, 0.75, 0.75}};
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (int iz = 0; iz < spec.cells[2]; ++iz)
        for (int iy = 0; iy < spec.cells[1]; ++iy)
            for (int ix = 0; ix < spec.cells[0]; ++ix)
                for (const auto& b : basis) {
                    Particle p;
                    p.species = speciesOf[sys.particles.size()];
                    p.r = Vec3((ix + b[0]) * a, (iy + b[1]) * a, (iz + b[2]) * a);
                    const double sd = std::sqrt(spec.temperature / sys.species[p.species].mass);
                    p.v = Vec3(gauss(sys.rng), gauss(sys.rng), gauss(sys.rng)) * sd;
                    sys.particles.push_back(p);
                }
    if (spec.random) {
        double packing = 0;
        for (std::uint32_t i = 0; i < sys.size(); ++i) packing += M_PI / 6 * std::pow(sys.diameter(i), 3);
        packing /= W.x() * W.y() * W.z();
        if (packing > kMaxRandomPacking)
            throw InputError("--random: packing fraction " + formatFixed(packing, 3) + " is above " +
                             formatReadable(kMaxRandomPacking) +
                             ", where random placement without overlaps gets "
                             "slow (it jams near 0.38); start from the lattice (without --random)");
        if (!walls.any()) placeAtRandom(sys, L, maxDiameter);
        else {  // in the room between the walls, then moved up from the wall at 0
            Vec3 room = W, floor = Vec3::Zero();
            for (int k = 0; k < 3; ++k)
                if (walls.walled[k]) {
                    floor[k] = (k == walls.last ? 2 * walls.amplitude : 0.0) + 0.5 * maxDiameter;
                    room[k] = W[k] - floor[k] - 0.5 * maxDiameter;
                    if (!(room[k] >= maxDiameter))
                        throw InputError("--walls: no room between the walls across " + std::string(1, "xyz"[k]));
                }
            placeAtRandom(sys, room, maxDiameter);
            for (auto& p : sys.particles) p.r += floor;
        }
    } else if (walls.any()) {
        fitBetweenWalls(sys, walls, W, a, maxDiameter);
    }
    thermalise(sys, spec.temperature);

    const std::vector<std::pair<std::string, std::string>> box{
        {"lx", formatDouble(L.x())}, {"ly", formatDouble(L.y())}, {"lz", formatDouble(L.z())}};
    if (spec.shearRate > 0) {
        for (auto& p : sys.particles) p.v.x() += spec.shearRate * (p.r.y() - 0.5 * L.y());
        auto sheared = box;
        sheared.push_back({"shear_rate", formatDouble(spec.shearRate)});
        addPlugin(sys, "Boundary", "LeesEdwards", sheared);
        addPlugin(sys, "Dynamics", "SLLOD", {});
    } else {
        addPlugin(sys, "Boundary", "Periodic", box);
        if (spec.gravity != Vec3::Zero())
            addPlugin(sys, "Dynamics", "Gravity",
                      {{"gx", formatDouble(spec.gravity.x())},
                       {"gy", formatDouble(spec.gravity.y())},
                       {"gz", formatDouble(spec.gravity.z())}});
        else addPlugin(sys, "Dynamics", "Newtonian", {});
    }
    addPlugin(sys, "Interaction", "HardSphere", {{"alpha", formatDouble(spec.alpha)}});
    // Cell crossings under gravity are parabolas, which CellList alone follows.
    const std::string neighbourhood = spec.neighbourhood != "auto" ? spec.neighbourhood
                                      : spec.gravity != Vec3::Zero()
                                          ? std::string(spec.density < 0.35 ? "CellList" : "CellList:stencils=true")
                                          : chooseNeighbourhood(spec.density, spec.shearRate, L, maxDiameter);
    addPluginSpec(sys, "Neighbourhood", neighbourhood);
    if (sys.dynamics->accelerated() && !sys.neighbourhood->followsAcceleration())
        throw UsageError("--gravity: the neighbourhood " + sys.neighbourhood->type() +
                         " predicts its events on straight lines, the particles fly on parabolas; use CellList (the "
                         "default with --gravity)");
    if (walls.any()) {
        auto attributes = walls.attributes;
        for (int k = 0; k < 3; ++k)
            if (walls.walled[k]) attributes.emplace_back(std::string("width_") + "xyz"[k], formatDouble(W[k]));
        try {
            addPlugin(sys, "Local", "Walls", attributes);
        } catch (const InputError& e) {
            throw InputError("--walls '" + spec.walls + "': " + e.what());
        }
    }
    addPlugin(sys, "Output", spec.shearRate > 0 ? "Shear" : "Thermo", {});
    return system;
}

}  // namespace ricochet
