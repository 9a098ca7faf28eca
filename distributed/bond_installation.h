#pragma once
// A case's bonds installed on a decomposed run: the bonds, bond store
// indices, report and time step of the serial installation
// (install_case_bonds, dem/bond_installation.h), bit for bit, without any
// rank holding the whole state for it.
//
// Why it can be split. The serial choice depends on the candidates only
// through their ids and a few numbers: they are sorted by (lower id, higher
// id), the Fisher–Yates shuffle permutes positions in that order (so which
// positions are bonded follows from their count and the seed alone), the
// specimen calibration of R̄ sums each candidate's radii and centre distance
// in that order, and the options need the grains' radii (D50, their volume).
// The bonds themselves need the pair's geometry, which the rank computing
// the pair holds. And the serial bond store takes the new bonds in the order
// of the pair list, which in a distributed run (particles in id order) is id
// order too: the k-th bonded candidate by ids is store entry n_old + k.
//
// So: every rank rebuilds its pair list (the serial installation does so
// too) and lists the candidates among the pairs it computes (each pair
// once); rank 0 gathers them (ids, radii, distance: 40 B each) and every
// owned grain's radius (16 B), makes the choices as the serial code makes
// them (the same functions, on the same numbers in the same order), and
// sends each rank which of its candidates to bond and at which index of the
// serial store. Each rank adds its bonds to its own store with those serial
// indices (exchange.h, BondRecord). The stable time step is a maximum over particles of sums over
// each particle's bonds: each rank sums its owned particles' bonds in the serial order
// (Exchange::bonded_pairs_of_owned brings the bonds other ranks compute), and the largest value
// over the ranks is the serial one (a ghost's partial sum of positive terms, rounded in the same
// order, never exceeds its owner's whole one). Rank 0's assembled state (assemble.h), from which
// the outputs are written, takes the bonds in one gather; the realised cement content counts every
// bond of the store, broken ones whose grains may now sit on any two ranks included, and is taken
// there.

#include "dem/bond_installation.h"
#include "distributed/exchange.h"

namespace cemdem::distributed {

// Collective: every rank calls it with the same parameters. `local`: this
// rank's part of the run, decomposed by `exchange`; `whole`: rank 0's
// assembled state (null elsewhere), which receives the new state. Returns
// the options and report on every rank. An error (bad options, bonds wider
// than their spheres) is found on rank 0 before any rank changes anything
// and thrown on every rank (ErrorEverywhere, exchange.h).
CaseBonds install_case_bonds(Simulation& local, Exchange& exchange, Simulation* whole,
                             const BondParameters& bp);

} // namespace cemdem::distributed
