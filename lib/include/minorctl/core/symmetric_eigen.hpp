#pragma once
// Eigen's SelfAdjointEigenSolver for fixed-size real matrices, heap-free by construction.
//
// Eigen 3.4's compute() holds two heap paths that never run for a fixed size but that the optimiser
// may leave in the image, where they link malloc/free (issue 24, item 7; docs/embedded.md):
// - Q is formed by `mat = HouseholderSequence(...)`, whose evalTo() runs the unblocked in-place
//   accumulation here (dst is the sequence's own storage) but also holds the blocked branch
//   (apply_block_householder_on_the_left, a Dynamic x Dynamic temporary): kept at -O3 and -O0;
// - the tridiagonalisation's selfadjointView() * vector product declares its buffers with
//   ei_declare_aligned_stack_constructed_variable, whose malloc fallback (for a null buffer, never
//   the case) only -O0 keeps.
// compute() below is Eigen 3.4.0's compute() line for line (SelfAdjointEigenSolver.h,
// Tridiagonalization.h, HouseholderSequence.h, SelfadjointMatrixVector.h), calling the same internal
// building blocks, with those two steps written out as the branch Eigen takes, so the heap paths are
// never instantiated.
//
// Bit for bit Eigen's result: the same operations in the same order on the same types. The class
// derives from Eigen's solver and adds no member, so its storage (and, in a vectorised build, the
// alignment every SIMD loop starts from) is the same too. tests/core/symmetric_eigen_test.cpp
// compares the two with memcmp.
#include <Eigen/Eigenvalues>

#if !EIGEN_VERSION_AT_LEAST(3, 4, 0) || EIGEN_VERSION_AT_LEAST(3, 4, 90)
#error \
    "symmetric_eigen.hpp mirrors Eigen 3.4's SelfAdjointEigenSolver::compute(): check it against this Eigen"
#endif

namespace minorctl {

template <typename MatrixType>
class FixedSelfAdjointEigenSolver : public Eigen::SelfAdjointEigenSolver<MatrixType> {
  using Base = Eigen::SelfAdjointEigenSolver<MatrixType>;
  using Scalar = typename MatrixType::Scalar;
  using RealScalar = typename Eigen::NumTraits<Scalar>::Real;
  static constexpr int kSize = MatrixType::RowsAtCompileTime;
  static_assert(kSize != Eigen::Dynamic && kSize == MatrixType::ColsAtCompileTime,
                "fixed-size square matrices only: a dynamic size allocates anyway");
  static_assert(!Eigen::NumTraits<Scalar>::IsComplex, "real matrices only");
  static_assert(!(MatrixType::Flags & Eigen::RowMajorBit),
                "column-major storage (the kernel call below)");

 public:
  FixedSelfAdjointEigenSolver() = default;

  template <typename InputType>
  explicit FixedSelfAdjointEigenSolver(const Eigen::EigenBase<InputType>& matrix,
                                       int options = Eigen::ComputeEigenvectors) {
    compute(matrix, options);
  }

  // Hides Base::compute, so that it is never instantiated. computeDirect (3x3) is Base's.
  template <typename InputType>
  FixedSelfAdjointEigenSolver& compute(const Eigen::EigenBase<InputType>& a_matrix,
                                       int options = Eigen::ComputeEigenvectors) {
    using Eigen::Lower;
    const InputType& matrix(a_matrix.derived());
    eigen_assert(matrix.cols() == matrix.rows());
    eigen_assert((options & ~(Eigen::EigVecMask | Eigen::GenEigMask)) == 0 &&
                 (options & Eigen::EigVecMask) != Eigen::EigVecMask && "invalid option parameter");
    const bool computeEigenvectors =
        (options & Eigen::ComputeEigenvectors) == Eigen::ComputeEigenvectors;
    const Eigen::Index n = matrix.cols();
    this->m_eivalues.resize(n, 1);

    if (n == 1) {
      this->m_eivec = matrix;
      this->m_eivalues.coeffRef(0, 0) = Eigen::numext::real(this->m_eivec.coeff(0, 0));
      if (computeEigenvectors) this->m_eivec.setOnes(n, n);
      this->m_info = Eigen::Success;
      this->m_isInitialized = true;
      this->m_eigenvectorsOk = computeEigenvectors;
      return *this;
    }

    typename Base::RealVectorType& diag = this->m_eivalues;
    typename Base::EigenvectorsType& mat = this->m_eivec;

    // map the matrix coefficients to [-1:1] to avoid over- and underflow (Eigen's comment)
    mat = matrix.template triangularView<Lower>();
    RealScalar scale = mat.cwiseAbs().maxCoeff();
    if (scale == RealScalar(0)) scale = RealScalar(1);
    mat.template triangularView<Lower>() /= scale;
    this->m_subdiag.resize(n - 1);
    this->m_hcoeffs.resize(n - 1);
    tridiagonalize(mat, diag, this->m_subdiag, this->m_hcoeffs, computeEigenvectors);

    this->m_info = Eigen::internal::computeFromTridiagonal_impl(
        diag, this->m_subdiag, Base::m_maxIterations, computeEigenvectors, this->m_eivec);

    // scale back the eigen values
    this->m_eivalues *= scale;

    this->m_isInitialized = true;
    this->m_eigenvectorsOk = computeEigenvectors;
    return *this;
  }

 private:
  // Eigen's internal::tridiagonalization_inplace(mat, diag, subdiag, hcoeffs, extractQ).
  template <typename DiagonalType, typename SubDiagonalType, typename CoeffVectorType>
  static void tridiagonalize(MatrixType& mat, DiagonalType& diag, SubDiagonalType& subdiag,
                             CoeffVectorType& hCoeffs, bool extractQ) {
    if constexpr (kSize == 3) {
      // Eigen's 3x3 specialisation: closed form, no Householder sequence.
      Eigen::internal::tridiagonalization_inplace(mat, diag, subdiag, hCoeffs, extractQ);
    } else {
      // The general selector's run(), with Q accumulated by accumulate_householder_in_place.
      tridiagonalize_householder(mat, hCoeffs);
      diag = mat.diagonal().real();
      subdiag = mat.template diagonal<-1>().real();
      if (extractQ) accumulate_householder_in_place(mat, hCoeffs);
    }
  }

  // internal::tridiagonalization_inplace(matA, hCoeffs) (Golub and Van Loan, algorithm 8.3.1), its
  // selfadjointView<Lower>() * (h v) written as the kernel call Eigen's product makes for it.
  template <typename CoeffVectorType>
  static void tridiagonalize_householder(MatrixType& matA, CoeffVectorType& hCoeffs) {
    using Eigen::Index;
    using Eigen::numext::conj;
    const Index n = matA.rows();
    eigen_assert(n == hCoeffs.size() + 1 || n == 1);
    for (Index i = 0; i < n - 1; ++i) {
      const Index remainingSize = n - i - 1;
      RealScalar beta;
      Scalar h;
      matA.col(i).tail(remainingSize).makeHouseholderInPlace(h, beta);

      // Apply similarity transformation to remaining columns,
      // i.e., A = H A H' where H = I - h v v' and v = matA.col(i).tail(n-i-1)
      matA.col(i).coeffRef(i + 1) = 1;

      // hCoeffs.tail(n-i-1).noalias() = (matA.bottomRightCorner(remainingSize, remainingSize)
      //     .template selfadjointView<Lower>() * (conj(h) * matA.col(i).tail(remainingSize)));
      // is generic_product_impl_base::evalTo: setZero, then selfadjoint_product_impl::run with
      // alpha 1, whose blas_traits take h out of the right-hand side (1 * 1 * h = h exactly) and
      // pass both vectors' own storage (inner stride 1) to the kernel.
      auto dest = hCoeffs.tail(n - i - 1);
      dest.setZero();
      auto corner = matA.bottomRightCorner(remainingSize, remainingSize);
      const auto v = matA.col(i).tail(remainingSize);
      Eigen::internal::selfadjoint_matrix_vector_product<
          Scalar, Index, Eigen::ColMajor, Eigen::Lower, false,
          false>::run(remainingSize, &corner.coeffRef(0, 0), corner.outerStride(), v.data(),
                      dest.data(), Scalar(1) * Scalar(1) * (conj(h) * Scalar(1)));

      hCoeffs.tail(n - i - 1) +=
          (conj(h) * RealScalar(-0.5) *
           (hCoeffs.tail(remainingSize).dot(matA.col(i).tail(remainingSize)))) *
          matA.col(i).tail(n - i - 1);

      matA.bottomRightCorner(remainingSize, remainingSize)
          .template selfadjointView<Eigen::Lower>()
          .rankUpdate(matA.col(i).tail(remainingSize), hCoeffs.tail(remainingSize), Scalar(-1));

      matA.col(i).coeffRef(i + 1) = beta;
      hCoeffs.coeffRef(i) = h;
    }
  }

  // HouseholderSequence<MatrixType, CoeffVectorType>(mat, hCoeffs).setLength(n - 1).setShift(1)
  // .evalTo(mat): its in-place branch, the one Eigen takes here (dst and the vectors are `mat`).
  template <typename CoeffVectorType>
  static void accumulate_householder_in_place(MatrixType& dst, const CoeffVectorType& coeffs) {
    using Eigen::Index;
    constexpr Index kShift = 1;
    const Index rows = dst.rows();
    const Index vecs = rows - 1;  // setLength(n - 1)
    // evalTo(DestType&)'s workspace, of the same type
    Eigen::Matrix<Scalar, MatrixType::RowsAtCompileTime, 1, Eigen::AutoAlign | Eigen::ColMajor,
                  MatrixType::MaxRowsAtCompileTime, 1>
        workspace(rows);
    dst.diagonal().setOnes();
    dst.template triangularView<Eigen::StrictlyUpper>().setZero();
    for (Index k = vecs - 1; k >= 0; --k) {
      const Index cornerSize = rows - k - kShift;
      // essentialVector(k): hseq_side_dependent_impl<..., OnTheLeft>, the same Block type
      const Index start = k + 1 + kShift;
      const Eigen::Block<const MatrixType, Eigen::Dynamic, 1> essential(dst, start, k, rows - start,
                                                                        1);
      dst.bottomRightCorner(cornerSize, cornerSize)
          .applyHouseholderOnTheLeft(essential, coeffs.coeff(k), workspace.data());
      // clear the off diagonal vector
      dst.col(k).tail(rows - k - 1).setZero();
    }
    // clear the remaining columns if needed
    for (Index k = 0; k < dst.cols() - vecs; ++k) dst.col(k).tail(rows - k - 1).setZero();
  }
};

}  // namespace minorctl
