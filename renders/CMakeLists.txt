# renders/: offscreen rendering, video and reports (issue #9).
