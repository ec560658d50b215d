// Dynamics "Newtonian": free flight in straight lines; peculiar velocity = lab velocity.
#include "ricochet/registry.hpp"
#include "ricochet/system.hpp"

namespace ricochet {

class Newtonian : public Dynamics {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema("Dynamics", "Newtonian", "Free flight between events, no external field.");
        return schema;
    }
    Newtonian(const Config&, System&) {}
    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter&) const override {}
};

RICOCHET_REGISTER_PLUGIN(Dynamics, Newtonian)

}  // namespace ricochet
