"""The {p,q} group generator: the tiles' SU(1,1) maps, built ring by ring (:mod:`.rings`,
:mod:`.tiles`), their proper colouring through a finite quotient (:mod:`.coloring`), views that
recentre far pans (:mod:`.view`), colourings by name or per-face values (:mod:`.colorings`), tile adjacency and edge ownership (:mod:`.adjacency`) and the
edges as polylines (:mod:`.edges`). Imports core only."""
