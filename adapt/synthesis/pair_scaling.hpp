#pragma once
// Products with the real form U diag(w) U^H of a conjugate-pair structured diagonal
// (w_p(i) = conj(w_i), pairs adjacent as in conjugate_pairs.hpp): per pair a 2 x 2 block
// [[Re w, -Im w], [Im w, Re w]], a real w on a real eigenvalue. So the real form of
// diag(x) M diag(y) is D_x (U M U^H) D_y: O(n^2) real work on a real form computed once.

#include <Eigen/Dense>
#include <vector>

namespace midaas::synthesis {

// R <- D_w R.
void scale_rows_by_pair_diagonal(const std::vector<Eigen::Index>& partner,
                                 const Eigen::VectorXcd& w, Eigen::MatrixXd& R);
// R <- R D_w.
void scale_cols_by_pair_diagonal(const std::vector<Eigen::Index>& partner,
                                 const Eigen::VectorXcd& w, Eigen::MatrixXd& R);
// R <- R + D_w.
void add_pair_diagonal(const std::vector<Eigen::Index>& partner, const Eigen::VectorXcd& w,
                       Eigen::MatrixXd& R);

}  // namespace midaas::synthesis
