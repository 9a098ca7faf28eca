# The snapshot format: snapshots.h5 (snapshots.h), the HDF5 checkpoint
# archive (hdf5_archive.h) and the HDF5 driver under both. The triaxial runs
# write it; `cemdem analyze` (analysis/), `cemdem compare` and the gap tool
# read it. Depends on dem only.
add_library(cemdem_snapshot STATIC
  snapshots.cc
  hdf5_archive.cc
  hdf5_driver.cc
)
target_include_directories(cemdem_snapshot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cemdem_snapshot PUBLIC cemdem_dem PRIVATE cemdem_warnings)

# snapshots.h5 through the HDF5 C API, in the openmpi flavour that deal.II
# links (never the serial one: both flavours can load into one process, but
# their headers and hid_t must not mix; find_package(HDF5) would find the serial
# one, hence the explicit paths). The parallel flavour's H5public.h includes
# mpi.h, so the MPI headers are needed too; we call no MPI function (the HDF5
# library brings libmpi as its own dependency). Both stay PRIVATE: the header
# snapshots.h includes neither HDF5 nor MPI.
set(CEMDEM_HDF5_INCLUDE_DIR /usr/include/hdf5/openmpi CACHE PATH
    "HDF5 headers, openmpi flavour (the one deal.II links)")
set(CEMDEM_HDF5_LIBRARY /usr/lib/x86_64-linux-gnu/hdf5/openmpi/libhdf5.so CACHE FILEPATH
    "HDF5 library, openmpi flavour (the one deal.II links)")
find_path(CEMDEM_MPI_INCLUDE_DIR mpi.h
          HINTS /usr/lib/x86_64-linux-gnu/openmpi/include /usr/include/x86_64-linux-gnu/openmpi
          DOC "MPI headers (mpi.h), included by the parallel HDF5 headers")
if(NOT EXISTS ${CEMDEM_HDF5_INCLUDE_DIR}/hdf5.h OR NOT EXISTS ${CEMDEM_HDF5_LIBRARY}
   OR NOT CEMDEM_MPI_INCLUDE_DIR)
  message(FATAL_ERROR "HDF5 (openmpi flavour) or mpi.h not found: install libhdf5-openmpi-dev "
                      "(brought by libdeal.ii-dev) or set CEMDEM_HDF5_INCLUDE_DIR, "
                      "CEMDEM_HDF5_LIBRARY and CEMDEM_MPI_INCLUDE_DIR")
endif()
target_include_directories(cemdem_snapshot SYSTEM PRIVATE ${CEMDEM_HDF5_INCLUDE_DIR}
                                                          ${CEMDEM_MPI_INCLUDE_DIR})
target_link_libraries(cemdem_snapshot PRIVATE ${CEMDEM_HDF5_LIBRARY})
