# The error policy of thesis V.3.2 / V.6.2 as data: what to do with each error the feedback
# planner predicts. Format: docs/policy.md. These are the built-in defaults plus the thesis's own
# answers for DROP-INTO (V.4): a contact during the tilt or the shift "is not really very
# serious ... the user can choose to ignore the error condition".
lama: error-policy
defaults:
  accidental-contact: fatal
  missed-contact: fatal
rules:
  - step: DROP-INTO/ROTATE
    kind: accidental-contact
    decision: ignore
  - step: DROP-INTO/SHIFT
    kind: accidental-contact
    decision: ignore
