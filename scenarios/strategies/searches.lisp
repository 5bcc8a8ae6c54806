;;; Feedback searches (thesis V.5.1, Fig 5.14). Format: docs/strategies.md.
;;; The square spiral itself (SQUIRAL) is a pattern of steps whose size the planner takes as a
;;; fraction of the clearance; each probe below is one leg of it, repeated by the planner.

(STRATEGY PROBE-SEARCH (PEG HOLE)
  (DOC "Probing SQUIRAL: raise, step, lower until contact or until the peg goes below the surface.")
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (RAISE : (CHANGE Z)
    SUCH-THAT (FREE-TO-MOVE PEG X))
  (STEP : (CHANGE Y)
    SUCH-THAT (OVERLAPS (PEG FRONT) (HOLE FRONT)))
  (LOWER : (CHANGE Z WHILE (ZFORCE < "detect-contact"))
    SUCH-THAT (OR (CONTACT (PEG BOTTOM) (HOLE TOP))
                  (PARTLY (FITS-IN PEG HOLE)))))

(STRATEGY SLIDE-SEARCH (PEG HOLE)
  (DOC "Sliding SQUIRAL: keep contact with the surface and feel the peg drop into the hole.")
  (TYPE (PEG CYL) (HOLE CYL-HOLE))
  (TOUCH : (CHANGE Z WHILE (ZFORCE < "detect-contact"))
    SUCH-THAT (CONTACT (PEG BOTTOM) (HOLE TOP)))
  (SLIDE : (CHANGE Y WITH (ZFORCE = "contact-force"))
    SUCH-THAT (PARTLY (FITS-IN PEG HOLE)))
  (WIGGLE : (CHANGE R WITH (ZFORCE = "contact-force"))
    SUCH-THAT (PARTLY (FITS-IN PEG HOLE))))
