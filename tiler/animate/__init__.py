"""The animation: scene files (:mod:`.scene`), the clock (:mod:`.clock`), camera path
(:mod:`.camera`) and motif track (:mod:`.track`), motif loading (:mod:`.motifs`), the
:class:`~.animation.Animation` engine, stills and videos (:mod:`.export`, :mod:`.video`), the
realtime window (:mod:`.window`) and diagnostic plots (:mod:`.plot`). No argparse here."""
