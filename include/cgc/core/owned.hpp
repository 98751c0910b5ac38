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
#include <petscsection.h>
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
using OwnedSection = Owned<PetscSection, PetscSectionDestroy>;
using OwnedViewer = Owned<PetscViewer, PetscViewerDestroy>;
using OwnedOptions = Owned<PetscOptions, PetscOptionsDestroy>;

// A work vector of a DM's local layout, borrowed (DMGetLocalVector) and given back when its
// owner goes, a failing restore reported like a failing destroy above.
class LocalVec {
public:
  explicit LocalVec(DM dm) : dm_(dm) {}
  ~LocalVec() {
    if (v_ && DMRestoreLocalVector(dm_, &v_))
      (void)PetscError(PETSC_COMM_SELF, __LINE__, "cgc::LocalVec", __FILE__, PETSC_ERR_LIB, PETSC_ERROR_REPEAT,
                       "restoring a local vector failed");
  }
  LocalVec(const LocalVec&) = delete;
  LocalVec& operator=(const LocalVec&) = delete;
  PetscErrorCode get() { return DMGetLocalVector(dm_, &v_); }
  operator Vec() const { return v_; }

private:
  DM dm_;
  Vec v_ = nullptr;
};

}  // namespace cgc
