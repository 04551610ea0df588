// magdot-body-model: takes every joint's angles from magdot/joint_angles and
// publishes the whole body on magdot/skeleton: every segment's pose (by the
// rig's body tree) and every joint's latest angles. The logic is
// BodyModelService.
#include "body_model/node/body_model_service.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/service.h"

namespace magdot {

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot body-model service: magdot/joint_angles -> magdot/skeleton", "magdot-body-model"};
  dds::ServiceOptions so;
  std::string rig_path;
  body_model::BodyModelOptions o;
  app.add_option("--rig", rig_path, "Rig YAML file with a body section (config/rigs/body.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--body", o.body_id, "Id of the body on magdot/skeleton (default: the rig file's name)");
  app.add_option("--max-wait", o.max_wait_s,
                 "Seconds to wait for the other joints once one has a newer reading (default 0.1)")
      ->check(CLI::PositiveNumber);
  dds::add_service_options(app, so);
  return dds::run_service(app, so, argc, argv, [&] {
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    body_model::BodyModelService service(rig, o, dds::domain_from_env(so.domain));
    dds::wait_for_subscribers(service.output(), so, dds::kSkeletonTopic);
    dds::run_until_stopped(service, "magdot-body-model");
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
