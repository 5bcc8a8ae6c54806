;;; Insertion methods (thesis V.5.3). Format: docs/strategies.md.

(STRATEGY WIGGLE-INTO (PEG HOLE)
  (DOC "For very tight fits or friction: rock the peg about R while pushing, until it is in (V.5.3).")
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (WIGGLE+ : (SIMULT (CHANGE R) (CHANGE X WITH (AND (YFORCE = 0.) (ZFORCE = 0.))))
    SUCH-THAT (PARTLY (FITS-IN PEG HOLE)))
  (WIGGLE- : (SIMULT (CHANGE R) (CHANGE X WITH (AND (YFORCE = 0.) (ZFORCE = 0.))))
    SUCH-THAT (PARTLY (FITS-IN PEG HOLE)))
  (SETTLE : (MOVE R WITH (RFORCE = 0.))
    SUCH-THAT (ALIGNED- PEG HOLE))
  (PUSH : (CHANGE X WITH (AND (YFORCE = 0.) (ZFORCE = 0.)))
    SUCH-THAT (FITS-IN PEG HOLE)))

(STRATEGY INSERT (PEG HOLE)
  (DOC "The plan-level INSERT of Figs 1.7 and 1.8: a tight peg-in-hole insertion.")
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (DO : (PEG-IN-HOLE PEG HOLE)
    SUCH-THAT (FITS-IN PEG HOLE)))
