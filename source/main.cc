#include <deal.II/base/mpi.h>

#include <gyre/app/application.h>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return gyre::run_application(argc, argv);
}
