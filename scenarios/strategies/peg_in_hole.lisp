;;; Inoue's peg-in-hole insertion strategy as LAMA represents it (thesis Fig 1.10 and Fig 5.3).
;;; Format: docs/strategies.md. The motions are motions of the object in the hand relative to the
;;; REFERENCE frame; amounts and thresholds left out are chosen by the feedback planner from the
;;; geometry and the uncertainty (V.1.4, V.3).
;;;
;;; Differences from the scanned figure: the OCR's "(HOLE-FRONT)" is (HOLE FRONT); the MATE step's
;;; misplaced parenthesis is restored so that SUCH-THAT belongs to the step.

(STRATEGY PEG-IN-HOLE (PEG HOLE)
  (DOC "Drop the peg partway into the hole, align them, push it in (Inoue, V.1.1).")
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (REFERENCE (ALIGNED&CENTERED (REFERENCE X) (HOLE FRONT)))
  (PRE-REQS (CLEARANCE < 0.01))
  (INITIAL (AND (ALIGNED&CENTERED (PEG FRONT) (HOLE FRONT))
                (IN-FRONT-OF PEG HOLE)))
  (DROP : (DROP-INTO PEG HOLE)
    SUCH-THAT (PARTLY (FITS-IN PEG HOLE)))
  (MATE : (MATE PEG HOLE)
    SUCH-THAT (ALIGNED- PEG HOLE))
  (INSERT : (PUSH-INTO PEG HOLE)
    SUCH-THAT (FITS-IN PEG HOLE)))

(STRATEGY DROP-INTO (PEG HOLE)
  (DOC "Tilt, offset deliberately, and land the peg partway in the hole (V.4, Fig 5.12).")
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (ROTATE : (CHANGE R BY (RADIAN 0.1))
    SUCH-THAT (ALMOST (ALIGNED- PEG HOLE) (RADIAN 0.1)))
  (SHIFT : (CHANGE Y)
    SUCH-THAT (LEFT-OF (PEG CENTER) (HOLE CENTER)))
  (LANDING : (CHANGE X)
    SUCH-THAT (CONTACT (PEG FRONT) (HOLE FRONT))))

(STRATEGY MATE (PEG HOLE)
  (DOC "Find the edges of the hole, center on them, and turn the axes into line (V.1.1).")
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (EDGE+ : (CHANGE Z)
    SUCH-THAT (AND (ABOVE (PEG CENTER) (HOLE CENTER))
                   (CONTACT PEG (HOLE SIDE))))
  (SAVE1 : (SETQ Z1 ZPOS))
  (EDGE- : (CHANGE Z)
    SUCH-THAT (AND (BELOW (PEG CENTER) (HOLE CENTER))
                   (CONTACT PEG (HOLE SIDE))))
  (SAVE2 : (SETQ Z2 ZPOS))
  (CENTER : (MOVE Z)
    SUCH-THAT (BETWEEN (PEG CENTER) Z1 Z2))
  (CONTACT : (CHANGE Y)
    SUCH-THAT (CONTACT PEG (HOLE SIDE)))
  (MATE : (CHANGE R WITH (AND (ZFORCE = 0.) (YFORCE = "MAINTAIN-CONTACT")))
    SUCH-THAT (ALIGNED- PEG HOLE)))

(STRATEGY PUSH-INTO (PEG HOLE)
  (DOC "Push the peg into the hole with the other axes complying (V.5.3).")
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (PUSH : (CHANGE X WITH (AND (YFORCE = 0.) (ZFORCE = 0.)))
    SUCH-THAT (FITS-IN PEG HOLE)))
