#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/partitioner.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>

class Epetra_Import;

namespace riprap {
  /// The parallel layout of the Trilinos vectors of one DoF numbering: owned and
  /// ghosted, shared by every vector made from it. deal.II's Trilinos vectors each
  /// build their own Epetra map, which takes collective communication, and every copy
  /// between two vectors of different maps compares them, again collectively, and an
  /// owned-to-ghosted copy builds a new import. Vectors made here share their maps, so
  /// that copies between them stay local, and take their ghost values through one
  /// import made with the layout. Assembly into a vector with off-process entries goes
  /// through a deal.II vector, whose communication pattern is also made once, instead
  /// of an Epetra vector, which builds a map and an exporter at each compress().
  class VectorLayout
  {
  public:
    using Vector         = dealii::TrilinosWrappers::MPI::Vector;
    using RelevantVector = dealii::LinearAlgebra::distributed::Vector<double>;

    VectorLayout();
    ~VectorLayout();

    /// A new layout: @p owned of this rank, @p relevant the owned and ghost DoFs.
    void reinit(const dealii::IndexSet &owned,
                const dealii::IndexSet &relevant,
                const MPI_Comm          communicator);

    /// @p vector with the owned layout, zero.
    void make_owned(Vector &vector) const;
    /// @p vector with the ghosted layout, zero.
    void make_ghosted(Vector &vector) const;
    /// @p ghosted (made ghosted if it is not) holds the values of @p owned and their
    /// ghosts.
    void copy_with_ghosts(const Vector &owned, Vector &ghosted) const;

    /// The constrained entries of @p owned set from the others, as
    /// AffineConstraints::distribute() does, which builds a new ghosted vector and its
    /// import at each call. @p constraints: closed, on the relevant DoFs.
    void distribute(const dealii::AffineConstraints<double> &constraints,
                    Vector                                  &owned) const;

    /// @p vector of the owned and relevant DoFs, zero: to assemble into, or to read
    /// from where deal.II's vector finds its owned entries faster (Epetra finds those
    /// of a ghosted map by a hash, but for its first contiguous run of indices).
    void make_relevant(RelevantVector &vector) const;
    /// @p relevant (made so if it is not) holds the values of @p owned and their ghosts.
    void copy_with_ghosts(const Vector &owned, RelevantVector &relevant) const;
    /// Sums the off-process entries of @p assembled into their owners and puts the
    /// owned values into @p owned (made owned if it is not).
    void finish_assembly(RelevantVector &assembled, Vector &owned) const;

  private:
    Vector                         owned_template;
    Vector                         ghosted_template;
    dealii::IndexSet               owned_dofs;
    mutable Vector                 masters; ///< for distribute()
    std::unique_ptr<Epetra_Import> ghost_import;
    std::shared_ptr<const dealii::Utilities::MPI::Partitioner> relevant_partitioner;
  };
} // namespace riprap
