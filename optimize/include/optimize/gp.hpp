#pragma once
#include <cstddef>
#include <vector>

// A Gaussian-process model of a noisy objective over the unit cube, for the
// surrogate-assisted search (optimizer.algorithm: gp; docs/optimize.md,
// "The surrogate search"). Knows nothing of baffles: points, values and
// their noise only.
namespace optimize::gp {

// The kernel's hyperparameters, in the standardised units the model works
// in (values shifted by their mean and divided by their spread).
struct Hyper {
  std::vector<double> length;  // Matern 5/2 length scale per dimension (unit-cube units)
  double signal = 1.0;         // signal variance
  double noise = 1e-6;         // variance of a point whose noise is not known
};

struct Prediction {
  double mean = 0.0;  // of the noise-free objective, in the values' units
  double sd = 0.0;    // its standard deviation (the model's uncertainty, not the noise)
};

class Model {
 public:
  // Fit to points x (each in [0, 1]^d) with values y. noise[i] is the
  // variance of y[i] where it is known (an ensemble's variance of its mean)
  // and negative where it is not: one noise variance is then estimated for
  // those points with the other hyperparameters, by maximum marginal
  // likelihood (NLopt's BOBYQA from a few fixed starts: deterministic). The
  // constant mean is the generalised-least-squares one. Needs >= 2 points.
  static Model fit(std::vector<std::vector<double>> x, std::vector<double> y, std::vector<double> noise);

  // The same hyperparameters and standardisation, one more point taken as
  // exact (the kriging believer of a batch: its value is the model's own
  // mean there).
  Model believing(const std::vector<double>& u, double y) const;

  Prediction predict(const std::vector<double>& u) const;
  double log_likelihood() const { return lml_; }
  const Hyper& hyper() const { return hyper_; }
  std::size_t size() const { return x_.size(); }
  const std::vector<std::vector<double>>& points() const { return x_; }

 private:
  std::vector<std::vector<double>> x_;
  std::vector<double> z_;      // standardised values
  std::vector<double> noise_;  // standardised; negative: the estimated one
  double shift_ = 0.0, scale_ = 1.0;
  Hyper hyper_;
  // The factorised model: L L^T = K, alpha = K^-1 (z - mu 1), w = K^-1 1.
  std::vector<double> chol_, alpha_, w_;
  double mu_ = 0.0, one_w_ = 0.0, lml_ = 0.0;
  bool factorise();  // from x_, z_, noise_, hyper_; false when K is not positive definite
};

// Matern 5/2 correlation at scaled distance r.
double matern52(double r);

// Expected improvement below `best` of a value predicted as p: closed form,
// zero where the model is certain and no better.
double expected_improvement(const Prediction& p, double best);

}  // namespace optimize::gp
