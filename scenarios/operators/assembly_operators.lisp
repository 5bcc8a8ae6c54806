;; The assembly operators the Assembly Planner knows (thesis I.3 items (1)-(5), VI.2, VI.3).
;; Format: docs/assembly.md. What the planner knows of an operator is not how the manipulator
;; moves but: its options (which part is held, which clamped), the freedom each part must have,
;; what it tolerates, its clearance limits and the constraints it establishes.
;;
;; Roles are the operator's arguments (OBJ, OBJ1, OBJ2); (ONE-OF OBJ2) is any one of the parts
;; named by OBJ2 when it is written (AND [A ...] [B ...]).

(OPERATOR GRASP
  (ARGUMENTS OBJ)
  (REQUIRES (HAND-EMPTY) (GRASPABLE OBJ))
  (ESTABLISHES (HELD OBJ)))

(OPERATOR UNGRASP
  (ARGUMENTS OBJ)
  ;; Letting go must leave the part where it is: clamped, fastened to something clamped and
  ;; resting stably on it (Fig 6.2), or on the table where it started.
  (REQUIRES (HELD OBJ) (SUPPORTED OBJ))
  (ESTABLISHES (RELEASED OBJ)))

(OPERATOR PLACE-IN-VISE
  (ARGUMENTS OBJ)
  ;; The vise turns to -90, 0 or +90 degrees (VI.2); the hand only turns about the vertical, so
  ;; the vise takes the angle that lines its jaws up with the part as the hand holds it.
  (REQUIRES (HELD OBJ) (VISE-EMPTY) (CLAMPABLE OBJ))
  (ESTABLISHES (CLAMPED OBJ)))

(OPERATOR REMOVE-FROM-VISE
  (ARGUMENTS OBJ)
  ;; OBJ is the part held; what comes out of the vise is everything fastened to it.
  (REQUIRES (HELD OBJ) (IN-VISE OBJ))
  (ESTABLISHES (UNCLAMPED OBJ)))

(OPERATOR INSERT
  (ARGUMENTS OBJ1 OBJ2)           ; OBJ1 the peg, OBJ2 the hole
  ;; (1) options: "a pin can be inserted in a hole either while holding the pin or the object
  ;; with the hole" (I.3). Tried in this order.
  (OPTION HOLD-PEG (HELD OBJ1) (CLAMPED OBJ2) (FREE OBJ1))
  (OPTION HOLD-HOLE (HELD OBJ2) (CLAMPED OBJ1) (FREE OBJ2))
  ;; (2) the held part and the fixed one must line up: the fit's axes parallel (the hand turns
  ;; about z, the vise about y); (6) a path: a part fitted inside another is reached through that
  ;; part's opening, from above.
  (REQUIRES (ALIGNABLE OBJ1 OBJ2) (PATH-THROUGH-OPENING OBJ1 OBJ2))
  ;; (3) the uncertainty it tolerates: lateral, in inches, between the two parts (V.2.1: both
  ;; placements plus the robot's accuracy).
  (TOLERATES 0.1)
  ;; (4) radial clearance limits (in) of the peg-in-hole strategy (Fig 5.3, [Inoue]).
  (CLEARANCE 0.0001 0.02)
  ;; (5) a fit leaves the peg free to slide along and turn about its axis: a part fastened by it
  ;; to a clamped part is not itself clamped (VI.2: "nothing is holding the pin").
  (ESTABLISHES (FITS-IN OBJ1 OBJ2 (FREE-ALONG AXIS) (FREE-ABOUT AXIS))))

(OPERATOR PUSH-INTO
  (ARGUMENTS OBJ1 OBJ2)           ; OBJ1 the pin, OBJ2 one hole or (AND holes...)
  (ALIASES PUSH-THROUGH)
  ;; VI.2: hold one of the holed parts and push the pin (against something solid or the vise),
  ;; or clamp a holed part and push the pin with the hand. Every method needs the pin free.
  (OPTION HOLD-HOLED (HELD (ONE-OF OBJ2)) (FREE OBJ1) (FREE (ONE-OF OBJ2)))
  (OPTION CLAMP-HOLED (HELD OBJ1) (CLAMPED (ONE-OF OBJ2)) (FREE OBJ1))
  (REQUIRES (STURDY (ONE-OF OBJ2)))
  (TOLERATES 0.1)
  (CLEARANCE 0.0001 0.02)
  (ESTABLISHES (FITS-IN OBJ1 OBJ2 (FREE-ALONG AXIS) (FREE-ABOUT AXIS))))
