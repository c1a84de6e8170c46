// mechgen_add_model's options reach the generator: the consumer's model generated at build time
// with BAKE NAMESPACE acme::kin C_PREFIX fw (target consumer_3rpr_options) has its C++ kernels in
// namespace acme::kin without a Params argument (baked) and its C ABI as fw_consumer_3rpr_*;
// the two agree bit for bit, and with the default generation's C ABI (target consumer_3rpr_c:
// acme_) to rounding.
#include <consumer_3rpr/inverse_kinematics.hpp>  // from consumer_3rpr_options' folder

#include "acme_consumer_3rpr.h"
#include "fw_consumer_3rpr.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

namespace {

TEST(AddModelOptions, BakeNamespaceAndCPrefixApply) {
  const std::array<std::array<double, 3>, 3> poses{{{0.0, 0.0, 0.0}, {0.02, -0.01, 0.1}, {-0.03, 0.02, -0.2}}};
  for (const auto& pose : poses) {
    std::array<double, 3> baked{}, via_fw{}, via_acme{};
    ASSERT_EQ(acme::kin::inverse_kinematics(pose, baked), mechgen::Status::ok);  // no Params: baked
    ASSERT_EQ(fw_consumer_3rpr_inverse_kinematics_d(nullptr, pose.data(), via_fw.data()), MECHGEN_OK);
    ASSERT_EQ(acme_consumer_3rpr_inverse_kinematics_d(nullptr, pose.data(), via_acme.data()), MECHGEN_OK);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(baked[i], via_fw[i]) << "leg " << i + 1 << ": the baked C++ kernel and its C ABI";
      // baked constants are folded exactly, so the roundings differ from the run-time parameters'
      EXPECT_NEAR(baked[i], via_acme[i], 1e-15 * std::fabs(via_acme[i])) << "leg " << i + 1;
    }
  }
  EXPECT_NE(std::string(FW_CONSUMER_3RPR_GENERATOR_VERSION), "");
}

}  // namespace
