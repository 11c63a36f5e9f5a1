#include "ompl_ddp/model/model_description.h"

#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/hash.h"

namespace ompl_ddp::model {

ModelDescription describeModel(const DiffusionModel& m) {
  ModelDescription d;
  d.path = m.path();
  d.file_hash = util::fnv1a(util::readFile(m.path()));
  d.parameters = m.info().parameters;
  d.train_steps = m.info().steps;
  d.diffusion_steps = m.schedule().steps();
  d.base_dim = m.info().network.base_dim;
  return d;
}

}  // namespace ompl_ddp::model
