#pragma once
// Owners of PETSc objects (Vec, Mat, KSP, SNES, DM, IS, ...): the handle is destroyed when its
// owner goes, and a failing destroy is reported through PETSc's error handler rather than
// dropped (a destructor cannot return it). Where the caller can act on the error, destroy()
// returns it for PetscCall.
//
//   OwnedVec v;
//   PetscCall(VecDuplicate(x, v.address()));   // address() releases what v held first
//   PetscCall(VecAXPY(v, 1.0, x));             // converts to the handle
#include <petscdm.h>
#include <petscis.h>
#include <petscksp.h>
#include <petscmat.h>
#include <petscsf.h>
#include <petscsnes.h>
#include <petscvec.h>

#include <utility>

namespace cgc {

template <class Handle, PetscErrorCode (*Destroy)(Handle*)>
class Owned {
public:
  Owned() = default;
  explicit Owned(Handle h) : h_(h) {}
  ~Owned() { release_reporting(); }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  Owned(Owned&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Owned& operator=(Owned&& o) noexcept {
    if (this != &o) {
      release_reporting();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }

  operator Handle() const { return h_; }
  Handle get() const { return h_; }
  explicit operator bool() const { return h_ != nullptr; }
  // For PETSc's creators, which write the new handle through a pointer.
  Handle* address() {
    release_reporting();
    return &h_;
  }
  PetscErrorCode destroy() { return Destroy(&h_); }

private:
  void release_reporting() {
    if (!h_) return;
    const PetscErrorCode ierr = Destroy(&h_);
    if (ierr) (void)PetscError(PETSC_COMM_SELF, __LINE__, "cgc::Owned", __FILE__, ierr, PETSC_ERROR_REPEAT,
                               "destroying a PETSc object failed");
    h_ = nullptr;
  }

  Handle h_ = nullptr;
};

using OwnedVec = Owned<Vec, VecDestroy>;
using OwnedMat = Owned<Mat, MatDestroy>;
using OwnedKSP = Owned<KSP, KSPDestroy>;
using OwnedSNES = Owned<SNES, SNESDestroy>;
using OwnedDM = Owned<DM, DMDestroy>;
using OwnedIS = Owned<IS, ISDestroy>;
using OwnedSF = Owned<PetscSF, PetscSFDestroy>;
using OwnedNullSpace = Owned<MatNullSpace, MatNullSpaceDestroy>;

}  // namespace cgc
