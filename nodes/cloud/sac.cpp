// Sample-consensus plane and line fitting with PCL's estimators (see sac.hpp). The laser
// paper (Rusu et al., section IV) fits a plane to each cluster of vertical-normal points with
// RMSAC and then the two vertical door edges as lines; this is the generic part of those
// steps, with the estimator left to the pipeline.
#include "nodes/cloud/sac.hpp"

#include <pcl/sample_consensus/lmeds.h>
#include <pcl/sample_consensus/mlesac.h>
#include <pcl/sample_consensus/msac.h>
#include <pcl/sample_consensus/prosac.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/rmsac.h>
#include <pcl/sample_consensus/sac_model_line.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <unordered_set>

namespace lintel::cloud {
namespace {

using Model = pcl::SampleConsensusModel<pcl::PointXYZ>;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

const std::vector<std::string> kEstimators = {"ransac", "msac",  "rmsac",
                                              "mlesac", "lmeds", "prosac"};

std::unique_ptr<pcl::SampleConsensus<pcl::PointXYZ>> make_estimator(const Model::Ptr& model,
                                                                    const SacOptions& o) {
  const double t = o.distance_threshold_m;
  std::unique_ptr<pcl::SampleConsensus<pcl::PointXYZ>> sac;
  switch (o.estimator) {
    case SacEstimator::Ransac:
      sac = std::make_unique<pcl::RandomSampleConsensus<pcl::PointXYZ>>(model, t);
      break;
    case SacEstimator::Msac:
      sac = std::make_unique<pcl::MEstimatorSampleConsensus<pcl::PointXYZ>>(model, t);
      break;
    case SacEstimator::Rmsac: {
      // Chum & Matas' T(1,1) pre-test: one random point must fit before all are scored.
      // PCL's default pre-tests 10 % of the points, all of which must fit, which with 30 %
      // outliers essentially never passes, so it never stops early and keeps poor models.
      auto rmsac =
          std::make_unique<pcl::RandomizedMEstimatorSampleConsensus<pcl::PointXYZ>>(model, t);
      rmsac->setFractionNrPretest(
          100.0 / static_cast<double>(std::max<std::size_t>(1, model->getIndices()->size())));
      sac = std::move(rmsac);
      break;
    }
    case SacEstimator::Mlesac:
      sac = std::make_unique<pcl::MaximumLikelihoodSampleConsensus<pcl::PointXYZ>>(model, t);
      break;
    case SacEstimator::Lmeds:
      sac = std::make_unique<pcl::LeastMedianSquares<pcl::PointXYZ>>(model, t);
      break;
    case SacEstimator::Prosac:
      sac = std::make_unique<pcl::ProgressiveSampleConsensus<pcl::PointXYZ>>(model, t);
      break;
  }
  sac->setMaxIterations(o.max_iterations);
  sac->setProbability(o.probability);
  return sac;
}

struct Fit {
  Eigen::VectorXf coefficients;
  pcl::Indices inliers;
};

// One model on `candidates`: sample consensus, then (refine) least squares on the inliers
// and the inliers re-selected against the refined model. The refinement is unconstrained
// (PCL's optimizeModelCoefficients), so it is kept only while the constraint still holds.
std::optional<Fit> fit_once(const Model::Ptr& model, const SacOptions& o,
                            bool (*satisfies)(const Eigen::VectorXf&, const SacOptions&)) {
  auto sac = make_estimator(model, o);
  if (!sac->computeModel()) return std::nullopt;
  Fit fit;
  sac->getModelCoefficients(fit.coefficients);
  model->selectWithinDistance(fit.coefficients, o.distance_threshold_m, fit.inliers);
  if (o.refine && fit.inliers.size() > static_cast<std::size_t>(model->getSampleSize())) {
    Eigen::VectorXf refined;
    model->optimizeModelCoefficients(fit.inliers, fit.coefficients, refined);
    if (refined.allFinite() && satisfies(refined, o)) {
      pcl::Indices refined_inliers;
      model->selectWithinDistance(refined, o.distance_threshold_m, refined_inliers);
      if (refined_inliers.size() >= fit.inliers.size()) {
        fit.coefficients = refined;
        fit.inliers = std::move(refined_inliers);
      }
    }
  }
  if (fit.inliers.empty()) return std::nullopt;
  return fit;
}

double angle_to_axis(const Eigen::Vector3f& direction, const Eigen::Vector3d& axis) {
  const double c = std::abs(direction.cast<double>().normalized().dot(axis));
  return std::acos(std::min(1.0, c));
}

bool plane_satisfies(const Eigen::VectorXf& c, const SacOptions& o) {
  const double normal_to_axis = angle_to_axis(c.head<3>(), o.axis);
  switch (o.constraint) {
    case SacConstraint::Free:
      return true;
    case SacConstraint::Parallel:
      return std::abs(normal_to_axis - kDegToRad * 90.0) <= o.eps_angle_rad;
    case SacConstraint::Perpendicular:
      return normal_to_axis <= o.eps_angle_rad;
  }
  return true;
}

bool line_satisfies(const Eigen::VectorXf& c, const SacOptions& o) {
  return o.constraint == SacConstraint::Free ||
         angle_to_axis(c.segment<3>(3), o.axis) <= o.eps_angle_rad;
}

// PCL's SampleConsensusModelParallelPlane, ...PerpendicularPlane and ...ParallelLine reject a
// sample that breaks the constraint only when distances are asked for (they return none);
// MSAC, RMSAC and MLESAC score an empty distance list as a perfect model in their first
// iteration and then fail ("Estimated distances (0) differs than the normal of indices").
// Rejecting such a sample where its coefficients are computed makes the estimators skip it
// like a degenerate sample, which works for all six.
template <class Base>
class Constrained final : public Base {
 public:
  using Satisfies = bool (*)(const Eigen::VectorXf&, const SacOptions&);
  Constrained(const CloudXYZ::ConstPtr& cloud, const pcl::Indices& indices, const SacOptions& o,
              Satisfies satisfies)
      : Base(cloud, indices), options_(o), satisfies_(satisfies) {}
  bool computeModelCoefficients(const pcl::Indices& samples, Eigen::VectorXf& c) const override {
    return Base::computeModelCoefficients(samples, c) && satisfies_(c, options_);
  }

 private:
  SacOptions options_;
  Satisfies satisfies_;
};

Model::Ptr plane_model(const CloudXYZ::ConstPtr& cloud, const pcl::Indices& candidates,
                       const SacOptions& o) {
  using Plane = pcl::SampleConsensusModelPlane<pcl::PointXYZ>;
  if (o.constraint == SacConstraint::Free) return std::make_shared<Plane>(cloud, candidates);
  return std::make_shared<Constrained<Plane>>(cloud, candidates, o, plane_satisfies);
}

Model::Ptr line_model(const CloudXYZ::ConstPtr& cloud, const pcl::Indices& candidates,
                      const SacOptions& o) {
  using Line = pcl::SampleConsensusModelLine<pcl::PointXYZ>;
  if (o.constraint == SacConstraint::Free) return std::make_shared<Line>(cloud, candidates);
  return std::make_shared<Constrained<Line>>(cloud, candidates, o, line_satisfies);
}

double rms(const Model::Ptr& model, const Eigen::VectorXf& coefficients,
           const pcl::Indices& inliers) {
  std::vector<double> distances;
  model->setIndices(inliers);
  model->getDistancesToModel(coefficients, distances);
  double sum = 0;
  for (double d : distances) sum += d * d;
  return distances.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(distances.size()));
}

void remove(std::vector<int>& candidates, const pcl::Indices& taken) {
  const std::unordered_set<int> taken_set(taken.begin(), taken.end());
  std::erase_if(candidates, [&](int i) { return taken_set.count(i) != 0; });
}

// Fit, record, remove the inliers, repeat: the loop both fit_planes and fit_lines run.
template <class Result, class MakeModel, class ToResult>
std::vector<Result> fit_repeatedly(const CloudXYZ& cloud, std::vector<int> candidates,
                                   const SacOptions& o, std::size_t min_candidates,
                                   MakeModel make_model,
                                   bool (*satisfies)(const Eigen::VectorXf&, const SacOptions&),
                                   ToResult to_result) {
  std::vector<Result> results;
  // The SAC classes want a shared pointer; alias the caller's cloud instead of copying it.
  const CloudXYZ::ConstPtr shared(&cloud, [](const CloudXYZ*) {});
  const std::size_t min_inliers = static_cast<std::size_t>(std::max(1, o.min_inliers));
  while (static_cast<int>(results.size()) < o.max_models &&
         candidates.size() >= std::max(min_candidates, min_inliers)) {
    const Model::Ptr model = make_model(shared, candidates, o);
    const std::optional<Fit> fit = fit_once(model, o, satisfies);
    if (!fit || fit->inliers.size() < min_inliers) break;
    Result result = to_result(fit->coefficients);
    result.inliers.assign(fit->inliers.begin(), fit->inliers.end());
    std::sort(result.inliers.begin(), result.inliers.end());
    result.rms_m = rms(model, fit->coefficients, fit->inliers);
    results.push_back(std::move(result));
    remove(candidates, fit->inliers);
  }
  return results;
}

}  // namespace

graph::SpecBuilder& add_sac_params(graph::SpecBuilder& builder,
                                   std::vector<std::string> constraints) {
  return builder
      .param_enum("model", "free", std::move(constraints),
                  "orientation constraint: free, parallel to `axis` (contains the axis "
                  "direction), or perpendicular to it (plane normal along the axis)")
      .param_list("axis", std::vector<double>{0, 0, 1}, 3, "", "axis of the model constraint")
      .param_double("eps_angle_deg", 5.0, "deg", 0.0, 90.0, "allowed deviation from the constraint")
      .param_enum("estimator", "ransac", kEstimators,
                  "sample-consensus estimator (PROSAC samples best-first: low curvature first "
                  "when the cloud has normals, input order otherwise; LMedS needs the model to "
                  "hold more than half of the points)")
      .param_double("distance_threshold_m", 0.02, "m", 1e-6, 10.0,
                    "inlier distance to the model (about 2-3 sigma of the sensor noise)")
      .param_int("max_iterations", 1000, "", 1, 1'000'000, "sample-consensus iterations at most")
      .param_double("probability", 0.99, "", 0.5, 0.999999,
                    "wanted probability of drawing one outlier-free sample (ends early)")
      .param_bool("refine", true, "least-squares refit on the inliers, then inliers re-selected")
      .param_int("min_inliers", 10, "points", 1, 100'000'000, "smaller models end the search");
}

SacOptions sac_options(const graph::Params& params) {
  SacOptions o;
  const std::string& estimator = params.get_string("estimator");
  o.estimator = static_cast<SacEstimator>(
      std::find(kEstimators.begin(), kEstimators.end(), estimator) - kEstimators.begin());
  const std::string& model = params.get_string("model");
  o.constraint = model == "parallel"        ? SacConstraint::Parallel
                 : model == "perpendicular" ? SacConstraint::Perpendicular
                                            : SacConstraint::Free;
  const std::vector<double>& axis = params.get_list("axis");
  o.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
  if (o.axis.norm() < 1e-9)
    throw graph::NodeError("axis must not be [0, 0, 0]; give a direction such as [0, 0, 1]");
  o.axis.normalize();
  o.eps_angle_rad = params.get_double("eps_angle_deg") * kDegToRad;
  o.distance_threshold_m = params.get_double("distance_threshold_m");
  o.max_iterations = static_cast<int>(params.get_int("max_iterations"));
  o.probability = params.get_double("probability");
  o.refine = params.get_bool("refine");
  o.min_inliers = static_cast<int>(params.get_int("min_inliers"));
  return o;
}

Planes fit_planes(const CloudXYZ& cloud, std::vector<int> candidates, const SacOptions& o) {
  return fit_repeatedly<Plane>(
      cloud, std::move(candidates), o, 3, plane_model, plane_satisfies,
      [&](const Eigen::VectorXf& c) {
        Plane plane;
        Eigen::Vector4d coefficients = c.head<4>().cast<double>();
        coefficients /= coefficients.head<3>().norm();
        // Normal towards the frame origin; for planes through it
        // (within the inlier band): along the axis.
        const bool flip = std::abs(coefficients[3]) > o.distance_threshold_m
                              ? coefficients[3] < 0
                              : coefficients.head<3>().dot(o.axis) < 0;
        plane.coefficients = flip ? Eigen::Vector4d(-coefficients) : coefficients;
        return plane;
      });
}

Lines fit_lines(const CloudXYZ& cloud, std::vector<int> candidates, const SacOptions& o) {
  return fit_repeatedly<Line>(cloud, std::move(candidates), o, 2, line_model, line_satisfies,
                              [&](const Eigen::VectorXf& c) {
                                Line line;
                                line.point = c.head<3>().cast<double>();
                                line.direction = c.segment<3>(3).cast<double>().normalized();
                                if (line.direction.dot(o.axis) < 0)
                                  line.direction = -line.direction;
                                return line;
                              });
}

}  // namespace lintel::cloud
