#include <riprap/core/vector_layout.h>

#include <Epetra_Import.h>

#include <algorithm>

namespace riprap {
  using namespace dealii;

  namespace {
    bool same_map(const VectorLayout::Vector &a, const VectorLayout::Vector &b)
    {
      return a.trilinos_vector().Map().DataPtr() == b.trilinos_vector().Map().DataPtr();
    }
  } // namespace

  VectorLayout::VectorLayout()  = default;
  VectorLayout::~VectorLayout() = default;

  void VectorLayout::reinit(const IndexSet &owned,
                            const IndexSet &relevant,
                            const MPI_Comm  communicator)
  {
    owned_dofs = owned;
    owned_template.reinit(owned, communicator);
    ghosted_template.reinit(owned, relevant, communicator);
    ghost_import = std::make_unique<Epetra_Import>(
      ghosted_template.trilinos_vector().Map(), owned_template.trilinos_vector().Map());
    relevant_partitioner =
      std::make_shared<Utilities::MPI::Partitioner>(owned, relevant, communicator);
  }

  void VectorLayout::make_owned(Vector &vector) const
  {
    vector.reinit(owned_template);
  }

  void VectorLayout::make_ghosted(Vector &vector) const
  {
    vector.reinit(ghosted_template);
  }

  void VectorLayout::copy_with_ghosts(const Vector &owned, Vector &ghosted) const
  {
    if (!same_map(ghosted, ghosted_template))
      make_ghosted(ghosted);
    // An owned vector of this numbering made elsewhere imports as well, after Epetra
    // has compared its map with the import's.
    const int error =
      ghosted.trilinos_vector().Import(owned.trilinos_vector(), *ghost_import, Insert);
    AssertThrow(error == 0, ExcTrilinosError(error));
  }

  void VectorLayout::distribute(const AffineConstraints<double> &constraints,
                                Vector                          &owned) const
  {
    copy_with_ghosts(owned, masters);
    // Written in place: deal.II's element access would mark the vector as set and
    // make the next compress() build an exporter.
    Epetra_FEVector &values = owned.trilinos_vector();
    for (const auto &line : constraints.get_lines())
      if (owned_dofs.is_element(line.index))
        {
          double value = line.inhomogeneity;
          for (const auto &[master, weight] : line.entries)
            value += weight * masters(master);
          values[0][values.Map().LID(
            static_cast<TrilinosWrappers::types::int_type>(line.index))] = value;
        }
  }

  void VectorLayout::make_relevant(RelevantVector &vector) const
  {
    vector.reinit(relevant_partitioner);
  }

  void VectorLayout::copy_with_ghosts(const Vector &owned, RelevantVector &relevant) const
  {
    if (relevant.get_partitioner().get() != relevant_partitioner.get())
      make_relevant(relevant);
    AssertDimension(owned.locally_owned_size(), relevant.locally_owned_size());
    std::copy(owned.begin(), owned.end(), relevant.begin());
    relevant.update_ghost_values();
  }

  void VectorLayout::finish_assembly(RelevantVector &assembled, Vector &owned) const
  {
    assembled.compress(VectorOperation::add);
    if (!same_map(owned, owned_template))
      make_owned(owned);
    AssertDimension(assembled.locally_owned_size(), owned.locally_owned_size());
    std::copy(assembled.begin(), assembled.end(), owned.begin());
  }
} // namespace riprap
