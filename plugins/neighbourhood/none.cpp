// Neighbourhood "None": no candidate partners and no events of its own, for scenes without pair events
// (DSMC velocity samples, system/enskog_dsmc.cpp).
#include "ricochet/registry.hpp"
#include "ricochet/system.hpp"

namespace ricochet {

class NoNeighbourhood : public Neighbourhood {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema("Neighbourhood", "None",
                                         "No candidate partners, no events (scenes without pair events, e.g. DSMC).");
        return schema;
    }
    NoNeighbourhood(const Config&, System&) {}
    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter&) const override {}

    void build() override {}
    void gather(std::uint32_t, double, Candidates&) const override {}
    double nextEvent(std::uint32_t, double, std::uint32_t& data) const override {
        data = 0;
        return INFINITY;  // never (the queue caches an all-infinite top, so this costs nothing per event)
    }
    bool execute(std::uint32_t, std::uint32_t, double) override { return false; }
    void saveParticleState(ptree&) const override {}
    void loadParticleState(const ptree&, const std::string&) override {}
    void forgetParticleState() override {}
};

RICOCHET_REGISTER_PLUGIN(Neighbourhood, NoNeighbourhood)

}  // namespace ricochet
