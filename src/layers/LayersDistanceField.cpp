// eikomesh — growLayers on a solved DistanceField (kept apart so that the sampler overload links
// without the field stage's objects).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "layers/Layers.h"

#include "common/Log.h"


namespace eiko {

LayerStack growLayers(const Surface& surface, const DistanceField& field, const LayerOptions& options)
{
    const double T = layerDistances(options).empty() ? 0.0 : layerDistances(options).back();
    if (T > 0 && field.band() < usefulBandDepth(surface, options.side, T))
        logWarning("layers: the distance band (" + std::to_string(field.band()) +
                   ") is thinner than the layers (" + std::to_string(T) + "); paths will be limited");
    FieldSampler f = [&field](const Vec3& p, double& phi, Vec3& g) { return field.trySample(p, phi, g); };
    auto run = [&] { return growLayersWithStep(surface, f, options, 0.25 * field.voxelSize()); };
    return run();
}

} // namespace eiko
