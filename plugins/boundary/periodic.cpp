// Boundary "Periodic": a rectangular periodic box, nearest-image convention.
#include "ricochet/registry.hpp"
#include "ricochet/system.hpp"

namespace ricochet {

class PeriodicBox : public Boundary {
public:
    static const PluginSchema& describe() {
        static const PluginSchema schema = PluginSchema("Boundary", "Periodic", "Rectangular periodic box.")
                                               .real("lx", "", "sigma", "box length along x", 0)
                                               .real("ly", "", "sigma", "box length along y", 0)
                                               .real("lz", "", "sigma", "box length along z", 0);
        return schema;
    }
    PeriodicBox(const Config& config, System&) {
        length_ = Vec3(config.real("lx"), config.real("ly"), config.real("lz"));
        for (int a = 0; a < 3; ++a)
            if (!(length_[a] > 0)) config.fail(std::string("l") + "xyz"[a], "box length must be positive");
    }
    const PluginSchema& schema() const override { return describe(); }
    void save(ConfigWriter& out) const override {
        out.set("lx", length_.x()).set("ly", length_.y()).set("lz", length_.z());
    }
};

RICOCHET_REGISTER_PLUGIN(Boundary, PeriodicBox)

}  // namespace ricochet
