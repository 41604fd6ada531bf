#include "systole/mesh/gluing.hpp"

#include "orientation_parity.hpp"

namespace systole::mesh {

std::array<Index, 3> reverse_face(const std::array<Index, 3>& f) {
  return {-f[2] - 1, -f[1] - 1, -f[0] - 1};
}

GluingReport analyze_gluing(Index num_edges, std::vector<std::array<Index, 3>>& faces, bool reorient) {
  GluingReport r;
  // uses[e] = list of (face, sign) for label e
  std::vector<std::vector<std::pair<Index, int>>> uses(static_cast<size_t>(num_edges));
  for (size_t f = 0; f < faces.size(); ++f)
    for (Index l : faces[f]) {
      Index e = l >= 0 ? l : -l - 1;
      if (e < num_edges) uses[static_cast<size_t>(e)].push_back({static_cast<Index>(f), l >= 0 ? 1 : -1});
    }
  std::vector<std::vector<std::pair<Index, int>>> adj(faces.size());
  for (Index e = 0; e < num_edges; ++e) {
    auto& u = uses[static_cast<size_t>(e)];
    if (u.size() != 2) continue;
    int same = u[0].second == u[1].second;
    if (same) r.same_sign_labels.push_back(e);
    if (u[0].first == u[1].first) {
      if (same) r.orientable = false;  // a face glued to itself with a twist
      continue;
    }
    adj[static_cast<size_t>(u[0].first)].push_back({u[1].first, same});
    adj[static_cast<size_t>(u[1].first)].push_back({u[0].first, same});
  }
  std::vector<int> parity;
  if (!detail::orientation_parity(adj, parity).empty()) r.orientable = false;
  if (r.orientable) {
    for (size_t f = 0; f < faces.size(); ++f)
      if (parity[f] == 1) {
        r.reoriented_faces.push_back(static_cast<Index>(f));
        if (reorient) faces[f] = reverse_face(faces[f]);
      }
  }
  return r;
}

}  // namespace systole::mesh
