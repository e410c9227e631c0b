// The momentum kernel four doubles wide. Debian's deal.II is configured without SIMD
// (VectorizedArray of one double, and only that width instantiated in the library), so
// this file turns AVX2 on for itself alone: it is built with -mavx2 -mfma, declares
// the width before any deal.II header sees it, and instantiates here what the library
// lacks for that width (the matrix-free setup and the face evaluators, for the degrees
// up to the default). Nothing of that width crosses into the other files, which see
// only MomentumOperator<dim>::Kernel; the kernel runs where the CPU has AVX2 and FMA.
//
// config.h sets the width and then reads numbers.h, which fixes the default
// VectorizedArray width from it: numbers.h is held back until the width is changed.
#define dealii_numbers_h
#include <deal.II/base/config.h>
#undef dealii_numbers_h
#undef DEAL_II_VECTORIZATION_WIDTH_IN_BITS
#define DEAL_II_VECTORIZATION_WIDTH_IN_BITS 256
#include <deal.II/base/numbers.h>
// The face evaluators for the degrees up to the kernel's (simd_kernel_degree).
#define FE_EVAL_FACTORY_DEGREE_MAX 2

#include <deal.II/matrix_free/dof_info.templates.h>
#include <deal.II/matrix_free/evaluation_template_factory.templates.h>
// The face evaluators' file has the same include guard as the cells'.
#undef dealii_matrix_free_evaluation_template_factory_templates_h
#include <deal.II/matrix_free/evaluation_template_face_factory.templates.h>
#include <deal.II/matrix_free/evaluation_template_factory_hanging_nodes.templates.h>
#include <deal.II/matrix_free/mapping_info.templates.h>
#include <deal.II/matrix_free/mapping_info_storage.templates.h>
#include <deal.II/matrix_free/matrix_free.templates.h>
#include <deal.II/matrix_free/shape_info.templates.h>

#include <riprap/fluid/momentum_kernel.h>

static_assert(dealii::VectorizedArray<double>::size() == 4,
              "this file must be built with AVX2");
static_assert(riprap::simd_kernel_degree <= FE_EVAL_FACTORY_DEGREE_MAX,
              "the face evaluators must cover the kernel's degree");

namespace riprap {
  using Wide = VectorizedArray<double, 4>;

  template <int dim>
  std::unique_ptr<typename MomentumOperator<dim>::Kernel> make_avx2_momentum_kernel()
  {
    return std::make_unique<MomentumKernel<dim, Wide, simd_kernel_degree>>();
  }

  template std::unique_ptr<MomentumOperator<2>::Kernel> make_avx2_momentum_kernel<2>();
  template std::unique_ptr<MomentumOperator<3>::Kernel> make_avx2_momentum_kernel<3>();
} // namespace riprap
