// Explicit instantiations of the model templates for double and the linearization Jet.
#include "quadtune/autodiff.hpp"
#include "quadtune/model/allocation.hpp"
#include "quadtune/model/quadrotor.hpp"

namespace quadtune {

template QuadState<double> rigid_body_derivative(const VehicleParams&, double,
                                                 const QuadState<double>&,
                                                 const RotorVector<double>&);
template QuadState<LinearizationJet> rigid_body_derivative(const VehicleParams&, double,
                                                           const QuadState<LinearizationJet>&,
                                                           const RotorVector<LinearizationJet>&);
template QuadState<double> QuadrotorPlant::derivative(double, const QuadState<double>&,
                                                      const QuadInput<double>&) const;
template QuadState<LinearizationJet> QuadrotorPlant::derivative(
    double, const QuadState<LinearizationJet>&, const QuadInput<LinearizationJet>&) const;
template AllocationResult<double> allocate(const VehicleParams&, const VirtualInputs<double>&,
                                           double, AllocationMode);
template AllocationResult<LinearizationJet> allocate(const VehicleParams&,
                                                     const VirtualInputs<LinearizationJet>&, double,
                                                     AllocationMode);

}  // namespace quadtune
