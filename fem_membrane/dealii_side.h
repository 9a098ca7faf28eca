// The deal.II objects of the membrane: the Triangulation<2,3> of the open
// cylinder with its exact CylindricalManifold, and a Q1 vector-valued DoF
// handler used to write the deformed shell with DataOut. Included only by the
// .cc files that need deal.II (mesh.cc, output.cc).
#pragma once

#include "internal.h"

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/tria.h>

#include <vector>

namespace cemdem::membrane {

struct DealiiSide {
  dealii::Triangulation<2, 3> triangulation;
  dealii::FESystem<2, 3> fe{dealii::FE_Q<2, 3>(1), 3};
  dealii::DoFHandler<2, 3> dof_handler;
  std::vector<unsigned int> node_dof;       // 3 per node: dof index of component c
  std::vector<unsigned int> cell_of_active; // our cell index of each active cell
};

} // namespace cemdem::membrane
