#pragma once
// Angle errors against the truth (`magdot eval`): RMSE, mean, max per joint
// and angle, coverage (rows written / truth rows), and where the rows carry
// their σ, the fraction of rows whose error lies within 2σ (about 95 % when
// σ is honest).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/results_csv.h"

namespace magdot::tracking {

struct ErrorStats {
  long n = 0;
  double sum = 0, sum2 = 0, max_abs = 0;
  double last = 0;  // the latest error added
  long with_sigma = 0, within_2sigma = 0;
  void add(double e);
  void add(double e, const std::optional<double>& sigma);
  // Of the rows with a σ, the fraction within 2σ (NaN without any).
  double within_2sigma_fraction() const;
  double rmse() const;
  double mean() const { return n ? sum / n : 0.0; }
};

struct JointEvaluation {
  long truth_rows = 0, matched = 0;
  ErrorStats theta, phi;
  bool has_phi = false;
  double coverage() const { return truth_rows ? double(matched) / truth_rows : 0.0; }
};

// Rows are matched on (t_s, joint); `skip_s` leaves out the first seconds.
std::map<std::string, JointEvaluation> evaluate(const std::vector<AngleRow>& truth,
                                                const std::vector<AngleRow>& angles, double skip_s = 0.0);
std::string format_evaluation(const std::map<std::string, JointEvaluation>& e);

}  // namespace magdot::tracking
