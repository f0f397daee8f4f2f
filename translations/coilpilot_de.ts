<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE">
<context>
    <name>ReportText</name>
    <message>
        <source>Anchors</source>
        <translation>Anker</translation>
    </message>
    <message>
        <source>anchor</source>
        <translation>Anker</translation>
    </message>
    <message>
        <source>target</source>
        <translation>Ziel</translation>
    </message>
    <message>
        <source>error (mm)</source>
        <translation>Fehler (mm)</translation>
    </message>
    <message>
        <source>tracked error (mm)</source>
        <translation>getrackter Fehler (mm)</translation>
    </message>
    <message>
        <source>preload (N·mm)</source>
        <translation>Vorlast (N·mm)</translation>
    </message>
    <message>
        <source>peak (N·mm)</source>
        <translation>Spitze (N·mm)</translation>
    </message>
    <message>
        <source>max force (N)</source>
        <translation>max. Kraft (N)</translation>
    </message>
    <message>
        <source>The %1 calibration&apos;s fit refused its holds: %2</source>
        <translation>Die Anpassung der Kalibrierung %1 hat ihre Haltepunkte verworfen: %2</translation>
    </message>
    <message>
        <source>Actuator calibration</source>
        <translation>Aktorkalibrierung</translation>
    </message>
    <message>
        <source>chamber</source>
        <translation>Kammer</translation>
    </message>
    <message>
        <source>max error above %1 kPa (mm)</source>
        <translation>max. Fehler über %1 kPa (mm)</translation>
    </message>
    <message>
        <source>RMS above (mm)</source>
        <translation>RMS darüber (mm)</translation>
    </message>
    <message>
        <source>uncertain</source>
        <translation>unsicher</translation>
    </message>
    <message>
        <source>Runs</source>
        <translation>Läufe</translation>
    </message>
    <message>
        <source>run</source>
        <translation>Lauf</translation>
    </message>
    <message>
        <source>kind</source>
        <translation>Art</translation>
    </message>
    <message>
        <source>what</source>
        <translation>was</translation>
    </message>
    <message>
        <source>from (s)</source>
        <translation>ab (s)</translation>
    </message>
    <message>
        <source>length (s)</source>
        <translation>Dauer (s)</translation>
    </message>
    <message>
        <source>how it ended</source>
        <translation>wie er endete</translation>
    </message>
    <message>
        <source>The traces compared</source>
        <translation>Die Bahnfahrten im Vergleich</translation>
    </message>
    <message>
        <source>goals</source>
        <translation>Ziele</translation>
    </message>
    <message>
        <source>reached</source>
        <translation>erreicht</translation>
    </message>
    <message>
        <source>skipped</source>
        <translation>übersprungen</translation>
    </message>
    <message>
        <source>median (mm)</source>
        <translation>Median (mm)</translation>
    </message>
    <message>
        <source>p95 (mm)</source>
        <translation>p95 (mm)</translation>
    </message>
    <message>
        <source>max (mm)</source>
        <translation>max. (mm)</translation>
    </message>
    <message>
        <source>The go-to-targets compared</source>
        <translation>Die Zielanfahrten im Vergleich</translation>
    </message>
    <message>
        <source>final error (mm)</source>
        <translation>Endfehler (mm)</translation>
    </message>
    <message>
        <source>The anchor procedures compared</source>
        <translation>Die Ankerabläufe im Vergleich</translation>
    </message>
    <message>
        <source>anchors</source>
        <translation>Anker</translation>
    </message>
    <message>
        <source>mean error (mm)</source>
        <translation>mittlerer Fehler (mm)</translation>
    </message>
    <message>
        <source>max error (mm)</source>
        <translation>max. Fehler (mm)</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>unbekannt</translation>
    </message>
    <message>
        <source>%1 session: %2</source>
        <translation>Sitzung %1: %2</translation>
    </message>
    <message>
        <source>Run %1: %2 — %3 to %4 s (%5 s), %6</source>
        <translation>Lauf %1: %2 — %3 bis %4 s (%5 s), %6</translation>
    </message>
    <message>
        <source>%1 of %2 goals reached, %3 skipped; error median %4 mm, p95 %5 mm, max %6 mm (%7)</source>
        <translation>%1 von %2 Zielen erreicht, %3 übersprungen; Fehler Median %4 mm, p95 %5 mm, max. %6 mm (%7)</translation>
    </message>
    <message>
        <source>no goal reached</source>
        <translation>kein Ziel erreicht</translation>
    </message>
    <message>
        <source>target %1; the tip %2 mm from it at the end</source>
        <translation>Ziel %1; die Spitze am Ende %2 mm davon entfernt</translation>
    </message>
    <message>
        <source>%1 anchors; mean error %2 mm; max contact force %3 N</source>
        <translation>%1 Anker; mittlerer Fehler %2 mm; max. Kontaktkraft %3 N</translation>
    </message>
    <message>
        <source>no holds recorded</source>
        <translation>keine Haltepunkte aufgezeichnet</translation>
    </message>
    <message>
        <source>CoilPilot report</source>
        <translation>CoilPilot-Bericht</translation>
    </message>
    <message>
        <source>CoilPilot experiment report</source>
        <translation>CoilPilot-Versuchsbericht</translation>
    </message>
    <message>
        <source>1 session, reported by CoilPilot %1.</source>
        <translation>1 Sitzung, berichtet von CoilPilot %1.</translation>
    </message>
    <message>
        <source>%1 sessions, reported by CoilPilot %2.</source>
        <translation>%1 Sitzungen, berichtet von CoilPilot %2.</translation>
    </message>
    <message>
        <source>Figure %1. %2</source>
        <translation>Abbildung %1. %2</translation>
    </message>
    <message>
        <source>Comparison</source>
        <translation>Vergleich</translation>
    </message>
    <message>
        <source>session</source>
        <translation>Sitzung</translation>
    </message>
    <message>
        <source>command</source>
        <translation>Befehl</translation>
    </message>
    <message>
        <source>seed</source>
        <translation>Seed</translation>
    </message>
    <message>
        <source>duration (s)</source>
        <translation>Dauer (s)</translation>
    </message>
    <message>
        <source>goals reached</source>
        <translation>Ziele erreicht</translation>
    </message>
    <message>
        <source>median error (mm)</source>
        <translation>Median des Fehlers (mm)</translation>
    </message>
    <message>
        <source>mean anchor error (mm)</source>
        <translation>mittlerer Ankerfehler (mm)</translation>
    </message>
    <message>
        <source>safety events</source>
        <translation>Sicherheitsereignisse</translation>
    </message>
    <message>
        <source>%1 of %2</source>
        <translation>%1 von %2</translation>
    </message>
    <message>
        <source>built in: %1</source>
        <translation>eingebaut: %1</translation>
    </message>
    <message>
        <source>bench profile</source>
        <translation>Prüfstandsprofil</translation>
    </message>
    <message>
        <source>started (UTC)</source>
        <translation>begonnen (UTC)</translation>
    </message>
    <message>
        <source>recorded by</source>
        <translation>aufgezeichnet von</translation>
    </message>
    <message>
        <source>CoilPilot %1 (%2 clock)</source>
        <translation>CoilPilot %1 (Uhr: %2)</translation>
    </message>
    <message>
        <source>session file</source>
        <translation>Sitzungsdatei</translation>
    </message>
    <message>
        <source>duration</source>
        <translation>Dauer</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>runs</source>
        <translation>Läufe</translation>
    </message>
    <message>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <source>Safety events</source>
        <translation>Sicherheitsereignisse</translation>
    </message>
    <message>
        <source>time (s)</source>
        <translation>Zeit (s)</translation>
    </message>
    <message>
        <source>cause</source>
        <translation>Ursache</translation>
    </message>
    <message>
        <source>message</source>
        <translation>Meldung</translation>
    </message>
    <message>
        <source>IDLE</source>
        <translation>LEERLAUF</translation>
    </message>
    <message>
        <source>AUTO</source>
        <translation>AUTO</translation>
    </message>
    <message>
        <source>MANUAL</source>
        <translation>MANUELL</translation>
    </message>
    <message>
        <source>HOLD</source>
        <translation>HALTEN</translation>
    </message>
    <message>
        <source>SAFE HOLD</source>
        <translation>SICHERER HALT</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <translation>NOT-AUS</translation>
    </message>
    <message>
        <source>The path and the tip in the robot&apos;s base frame {B}</source>
        <translation>Die Bahn und die Spitze im Basisrahmen {B} des Roboters</translation>
    </message>
    <message>
        <source>The traced path (grey), the true tip (blue, the simulator&apos;s ground truth) and the tracked tip (orange), seen from above (x–y) and from the side (x–z).</source>
        <translation>Die abgefahrene Bahn (grau), die wahre Spitze (blau, die Referenz des Simulators) und die getrackte Spitze (orange), von oben (x–y) und von der Seite (x–z) gesehen.</translation>
    </message>
    <message>
        <source>top view</source>
        <translation>Draufsicht</translation>
    </message>
    <message>
        <source>side view</source>
        <translation>Seitenansicht</translation>
    </message>
    <message>
        <source>x (mm)</source>
        <translation>x (mm)</translation>
    </message>
    <message>
        <source>y (mm)</source>
        <translation>y (mm)</translation>
    </message>
    <message>
        <source>z (mm)</source>
        <translation>z (mm)</translation>
    </message>
    <message>
        <source>tracked tip</source>
        <translation>getrackte Spitze</translation>
    </message>
    <message>
        <source>path</source>
        <translation>Bahn</translation>
    </message>
    <message>
        <source>true tip</source>
        <translation>wahre Spitze</translation>
    </message>
    <message>
        <source>The tip&apos;s error at each goal along the path</source>
        <translation>Der Fehler der Spitze an jedem Ziel entlang der Bahn</translation>
    </message>
    <message>
        <source>The distance of the tip from each goal when it was reached; goals reached in contact with the plate are marked. A gap is a goal skipped.</source>
        <translation>Der Abstand der Spitze von jedem Ziel, als es erreicht wurde; in Kontakt mit der Platte erreichte Ziele sind markiert. Eine Lücke ist ein übersprungenes Ziel.</translation>
    </message>
    <message>
        <source>goal</source>
        <translation>Ziel</translation>
    </message>
    <message>
        <source>error</source>
        <translation>Fehler</translation>
    </message>
    <message>
        <source>in contact</source>
        <translation>in Kontakt</translation>
    </message>
    <message>
        <source>median %1 mm</source>
        <translation>Median %1 mm</translation>
    </message>
    <message>
        <source>p95 %1 mm</source>
        <translation>p95 %1 mm</translation>
    </message>
    <message>
        <source>The distribution of the tip&apos;s error over the goals reached</source>
        <translation>Die Verteilung des Fehlers der Spitze über die erreichten Ziele</translation>
    </message>
    <message>
        <source>The share of goals reached within each error, with the median, the 95th percentile and the maximum marked.</source>
        <translation>Der Anteil der innerhalb jedes Fehlers erreichten Ziele, mit Median, 95. Perzentil und Maximum markiert.</translation>
    </message>
    <message>
        <source>goals within (%)</source>
        <translation>Ziele innerhalb (%)</translation>
    </message>
    <message>
        <source>median %1</source>
        <translation>Median %1</translation>
    </message>
    <message>
        <source>max %1</source>
        <translation>max. %1</translation>
    </message>
    <message>
        <source>The session&apos;s timeline</source>
        <translation>Der Zeitverlauf der Sitzung</translation>
    </message>
    <message>
        <source>The runs (numbered as in the list of runs), the loop&apos;s mode (Idle, Auto: the closed loop, Manual: the keyboard, Hold, SafeHold, E-stop), the safety events and warnings, and each chamber&apos;s set point (dashed) and measured pressure (solid), on one time axis over the session.</source>
        <translation>Die Läufe (nummeriert wie in der Liste der Läufe), der Modus der Regelung (Leerlauf, Auto: der geschlossene Regelkreis, Manuell: die Tastatur, Halten, Sicherer Halt, Not-Aus), die Sicherheitsereignisse und Warnungen sowie Sollwert (gestrichelt) und gemessener Druck (durchgezogen) jeder Kammer, auf einer Zeitachse über die Sitzung.</translation>
    </message>
    <message>
        <source>mode</source>
        <translation>Modus</translation>
    </message>
    <message>
        <source>events</source>
        <translation>Ereignisse</translation>
    </message>
    <message>
        <source>safety event</source>
        <translation>Sicherheitsereignis</translation>
    </message>
    <message>
        <source>warning</source>
        <translation>Warnung</translation>
    </message>
    <message>
        <source>pressure (kPa)</source>
        <translation>Druck (kPa)</translation>
    </message>
    <message>
        <source>set %1</source>
        <translation>Soll %1</translation>
    </message>
    <message>
        <source>chamber %1</source>
        <translation>Kammer %1</translation>
    </message>
    <message>
        <source>Anchors against their targets on the plate</source>
        <translation>Anker gegenüber ihren Zielen auf der Platte</translation>
    </message>
    <message>
        <source>Left: each anchor (blue) where it went in and its target (black), in the plate&apos;s frame {S}, as the tracker placed it. Right: each anchor&apos;s offset from its target (tracked), with circles at the mean and the largest error (the ground truth where the bench is simulated).</source>
        <translation>Links: jeder Anker (blau), wo er eingesetzt wurde, und sein Ziel (schwarz), im Rahmen {S} der Platte, wie der Tracker ihn verortete. Rechts: der Versatz jedes Ankers von seinem Ziel (getrackt), mit Kreisen beim mittleren und beim größten Fehler (die Referenz, wo der Prüfstand simuliert ist).</translation>
    </message>
    <message>
        <source>on the plate</source>
        <translation>auf der Platte</translation>
    </message>
    <message>
        <source>x on the plate (mm)</source>
        <translation>x auf der Platte (mm)</translation>
    </message>
    <message>
        <source>y on the plate (mm)</source>
        <translation>y auf der Platte (mm)</translation>
    </message>
    <message>
        <source>offset from the target</source>
        <translation>Versatz vom Ziel</translation>
    </message>
    <message>
        <source>x offset (mm)</source>
        <translation>Versatz x (mm)</translation>
    </message>
    <message>
        <source>y offset (mm)</source>
        <translation>Versatz y (mm)</translation>
    </message>
    <message>
        <source>mean %1 mm</source>
        <translation>Mittel %1 mm</translation>
    </message>
    <message>
        <source>max %1 mm</source>
        <translation>max. %1 mm</translation>
    </message>
    <message>
        <source>Each anchor&apos;s implant error</source>
        <translation>Der Implantationsfehler jedes Ankers</translation>
    </message>
    <message>
        <source>The error of each anchor (bars: from the ground truth where the bench is simulated, else the tracker) and the tracked error (points), with the mean.</source>
        <translation>Der Fehler jedes Ankers (Balken: aus der Referenz, wo der Prüfstand simuliert ist, sonst vom Tracker) und der getrackte Fehler (Punkte), mit dem Mittelwert.</translation>
    </message>
    <message>
        <source>tracked</source>
        <translation>getrackt</translation>
    </message>
    <message>
        <source>The handle&apos;s torque for each anchor</source>
        <translation>Das Drehmoment des Griffs für jeden Anker</translation>
    </message>
    <message>
        <source>From the anchor&apos;s loading to its check: the preload (dashed, and when it was reached), the deployment peak the procedure measured (dashed) and the detected self-release (vertical line).</source>
        <translation>Vom Laden des Ankers bis zu seiner Prüfung: die Vorlast (gestrichelt, und wann sie erreicht war), die vom Ablauf gemessene Spitze beim Setzen (gestrichelt) und die erkannte Selbstfreigabe (senkrechte Linie).</translation>
    </message>
    <message>
        <source>anchor %1</source>
        <translation>Anker %1</translation>
    </message>
    <message>
        <source>time since loading (s)</source>
        <translation>Zeit seit dem Laden (s)</translation>
    </message>
    <message>
        <source>torque (N·mm)</source>
        <translation>Drehmoment (N·mm)</translation>
    </message>
    <message>
        <source>torque</source>
        <translation>Drehmoment</translation>
    </message>
    <message>
        <source>preload %1</source>
        <translation>Vorlast %1</translation>
    </message>
    <message>
        <source>preload reached</source>
        <translation>Vorlast erreicht</translation>
    </message>
    <message>
        <source>release</source>
        <translation>Freigabe</translation>
    </message>
    <message>
        <source>peak %1</source>
        <translation>Spitze %1</translation>
    </message>
    <message>
        <source>Contact force over time</source>
        <translation>Kontaktkraft über der Zeit</translation>
    </message>
    <message>
        <source>The force on the plate: the true force where the bench is simulated and the force the loop sensed through the SBA&apos;s compliance, with the 5.5 N line above which tissue is damaged.</source>
        <translation>Die Kraft auf die Platte: die wahre Kraft, wo der Prüfstand simuliert ist, und die Kraft, die die Regelung über die Nachgiebigkeit des SBA erfasste, mit der Linie bei 5,5 N, oberhalb derer Gewebe geschädigt wird.</translation>
    </message>
    <message>
        <source>force (N)</source>
        <translation>Kraft (N)</translation>
    </message>
    <message>
        <source>true force</source>
        <translation>wahre Kraft</translation>
    </message>
    <message>
        <source>sensed force</source>
        <translation>erfasste Kraft</translation>
    </message>
    <message>
        <source>tissue damage 5.5 N</source>
        <translation>Gewebeschaden 5,5 N</translation>
    </message>
    <message>
        <source>Displacement against pressure per chamber: %1 holds, the model before and after the fit</source>
        <translation>Auslenkung über dem Druck je Kammer: %1 Haltepunkte, das Modell vor und nach der Anpassung</translation>
    </message>
    <message>
        <source>Chamber %1</source>
        <translation>Kammer %1</translation>
    </message>
    <message>
        <source>tip displacement (mm)</source>
        <translation>Auslenkung der Spitze (mm)</translation>
    </message>
    <message>
        <source>measured, rising</source>
        <translation>gemessen, steigend</translation>
    </message>
    <message>
        <source>measured, falling</source>
        <translation>gemessen, fallend</translation>
    </message>
    <message>
        <source>model before</source>
        <translation>Modell vorher</translation>
    </message>
    <message>
        <source>model after</source>
        <translation>Modell nachher</translation>
    </message>
    <message>
        <source>stiction</source>
        <translation>Haftreibung</translation>
    </message>
    <message>
        <source>stiction band</source>
        <translation>Haftreibungsband</translation>
    </message>
    <message>
        <source>The paper&apos;s Fig. 3c: per chamber, the measured displacement against its pressure (up and down: the hysteresis) with the model before and after the fit; below %1 kPa (shaded) the films&apos; stiction.</source>
        <translation>Abb. 3c der Veröffentlichung: je Kammer die gemessene Auslenkung über ihrem Druck (auf und ab: die Hysterese) mit dem Modell vor und nach der Anpassung; unter %1 kPa (schattiert) die Haftreibung der Folien.</translation>
    </message>
    <message>
        <source>The fit&apos;s residual at each hold</source>
        <translation>Das Residuum der Anpassung an jedem Haltepunkt</translation>
    </message>
    <message>
        <source>The distance between the fitted model&apos;s tip and the tracked tip at each hold, against the hold&apos;s highest pressure; holds in the stiction band are not fitted.</source>
        <translation>Der Abstand zwischen der Spitze des angepassten Modells und der getrackten Spitze an jedem Haltepunkt, über dem höchsten Druck des Haltepunkts; Haltepunkte im Haftreibungsband werden nicht angepasst.</translation>
    </message>
    <message>
        <source>highest chamber pressure (kPa)</source>
        <translation>höchster Kammerdruck (kPa)</translation>
    </message>
    <message>
        <source>residual (mm)</source>
        <translation>Residuum (mm)</translation>
    </message>
    <message>
        <source>fitted</source>
        <translation>angepasst</translation>
    </message>
    <message>
        <source>not fitted</source>
        <translation>nicht angepasst</translation>
    </message>
    <message>
        <source>RMS %1 mm</source>
        <translation>RMS %1 mm</translation>
    </message>
    <message>
        <source>Tracker registration: each pose&apos;s residual and leave-one-out error</source>
        <translation>Tracker-Registrierung: Residuum und Leave-one-out-Fehler jeder Pose</translation>
    </message>
    <message>
        <source>Per pose, the registered model tip&apos;s distance from the tracked tip (bars) and the target registration error with that pose left out (points); FRE and TRE are their RMS.</source>
        <translation>Je Pose der Abstand der registrierten Modellspitze von der getrackten Spitze (Balken) und der Zielregistrierungsfehler ohne diese Pose (Punkte); FRE und TRE sind deren RMS.</translation>
    </message>
    <message>
        <source>pose</source>
        <translation>Pose</translation>
    </message>
    <message>
        <source>distance (mm)</source>
        <translation>Abstand (mm)</translation>
    </message>
    <message>
        <source>residual</source>
        <translation>Residuum</translation>
    </message>
    <message>
        <source>leave-one-out TRE</source>
        <translation>Leave-one-out-TRE</translation>
    </message>
    <message>
        <source>FRE %1 mm</source>
        <translation>FRE %1 mm</translation>
    </message>
    <message>
        <source>TRE %1 mm</source>
        <translation>TRE %1 mm</translation>
    </message>
    <message>
        <source>Photo measurement %1: %2</source>
        <translation>Fotomessung %1: %2</translation>
    </message>
    <message>
        <source>the photo, matches drawn</source>
        <translation>das Foto, Zuordnungen eingezeichnet</translation>
    </message>
    <message>
        <source>anchors against targets</source>
        <translation>Anker gegenüber Zielen</translation>
    </message>
    <message>
        <source>The photo with each anchor (circle, numbered) joined to its target, and the same in millimetres on the plate.</source>
        <translation>Das Foto mit jedem Anker (Kreis, nummeriert), mit seinem Ziel verbunden, und dasselbe in Millimetern auf der Platte.</translation>
    </message>
    <message>
        <source>The photo %1 is no longer there; the anchors and targets in millimetres as measured.</source>
        <translation>Das Foto %1 ist nicht mehr vorhanden; die Anker und Ziele in Millimetern, wie gemessen.</translation>
    </message>
    <message>
        <source>within (%)</source>
        <translation>innerhalb (%)</translation>
    </message>
    <message>
        <source>%1. seed %2</source>
        <translation>%1. Seed %2</translation>
    </message>
    <message>
        <source>%1, one line per session.</source>
        <translation>%1, eine Linie je Sitzung.</translation>
    </message>
    <message>
        <source>The trace error&apos;s distribution per session</source>
        <translation>Die Verteilung des Bahnfehlers je Sitzung</translation>
    </message>
    <message>
        <source>The anchors&apos; error&apos;s distribution per session</source>
        <translation>Die Verteilung des Ankerfehlers je Sitzung</translation>
    </message>
    <message>
        <source>anchor error (mm)</source>
        <translation>Ankerfehler (mm)</translation>
    </message>
    <message>
        <source>ground truth</source>
        <translation>Referenz</translation>
    </message>
    <message>
        <source>tracker</source>
        <translation>Tracker</translation>
    </message>
    <message>
        <source>another run began</source>
        <translation>ein anderer Lauf begann</translation>
    </message>
    <message>
        <source>trace</source>
        <translation>Bahnfahrt</translation>
    </message>
    <message>
        <source>measured</source>
        <translation>gemessen</translation>
    </message>
    <message>
        <source>the anchor procedure began</source>
        <translation>der Ankerablauf begann</translation>
    </message>
    <message>
        <source>anchor procedure</source>
        <translation>Ankerablauf</translation>
    </message>
    <message>
        <source>every anchor implanted</source>
        <translation>alle Anker implantiert</translation>
    </message>
    <message>
        <source>SAFE HOLD (the procedure aborted)</source>
        <translation>SICHERER HALT (Ablauf abgebrochen)</translation>
    </message>
    <message>
        <source>the procedure left its anchors</source>
        <translation>der Ablauf verließ seine Anker</translation>
    </message>
    <message>
        <source>E-stop</source>
        <translation>Not-Aus</translation>
    </message>
    <message>
        <source>manual control</source>
        <translation>manuelle Steuerung</translation>
    </message>
    <message>
        <source>the path done</source>
        <translation>Bahn abgeschlossen</translation>
    </message>
    <message>
        <source>reset</source>
        <translation>zurückgesetzt</translation>
    </message>
    <message>
        <source>stopped</source>
        <translation>gestoppt</translation>
    </message>
    <message>
        <source>the session ended</source>
        <translation>die Sitzung endete</translation>
    </message>
    <message>
        <source>go-to-target</source>
        <translation>Zielanfahrt</translation>
    </message>
    <message>
        <source>implant</source>
        <translation>Implantation</translation>
    </message>
    <message>
        <source>calibration</source>
        <translation>Kalibrierung</translation>
    </message>
    <message>
        <source>torque-capture</source>
        <translation>Drehmomenterfassung</translation>
    </message>
    <message>
        <source>measurement</source>
        <translation>Messung</translation>
    </message>
    <message>
        <source>virtual</source>
        <translation>virtuell</translation>
    </message>
    <message>
        <source>real</source>
        <translation>real</translation>
    </message>
</context>
<context>
    <name>coil::app::ConsoleController</name>
    <message>
        <source>Import</source>
        <translation>Import</translation>
    </message>
    <message>
        <source>Save registration to bench profile</source>
        <translation>Registrierung im Bench-Profil speichern</translation>
    </message>
    <message>
        <source>Bench profile (*.json)</source>
        <translation>Bench-Profil (*.json)</translation>
    </message>
    <message>
        <source>no device set for this role</source>
        <translation>für diese Rolle ist kein Gerät gesetzt</translation>
    </message>
    <message>
        <source>no device was made</source>
        <translation>es wurde kein Gerät angelegt</translation>
    </message>
    <message>
        <source>Quit</source>
        <translation>Beenden</translation>
    </message>
    <message>
        <source>The bench is live (%1). Quitting stops the robot and vents every chamber first; the E-STOP stays live until the window closes.</source>
        <translation>Der Prüfstand ist aktiv (%1). Beim Beenden wird zuerst der Roboter gestoppt und jede Kammer entlüftet; der NOT-AUS bleibt aktiv, bis sich das Fenster schließt.</translation>
    </message>
    <message>
        <source>Stop, vent and quit</source>
        <translation>Stoppen, entlüften, beenden</translation>
    </message>
    <message>
        <source>Quitting: stopping the robot and venting every chamber before the window closes. Esc or the E-STOP stops the pumps at once.</source>
        <translation>Beenden: der Roboter wird gestoppt und jede Kammer entlüftet, bevor sich das Fenster schließt. Esc oder NOT-AUS stoppt die Pumpen sofort.</translation>
    </message>
    <message>
        <source>the bench is stopping</source>
        <translation>der Prüfstand wird gestoppt</translation>
    </message>
</context>
<context>
    <name>coil::ui::ActuatorPlotView</name>
    <message>
        <source>Displacement against pressure per chamber: %1 holds, the model before and after the fit</source>
        <translation>Auslenkung über dem Druck je Kammer: %1 Haltepunkte, das Modell vor und nach der Anpassung</translation>
    </message>
    <message>
        <source>Chamber %1</source>
        <translation>Kammer %1</translation>
    </message>
    <message>
        <source>pressure (kPa)</source>
        <translation>Druck (kPa)</translation>
    </message>
    <message>
        <source>tip displacement (mm)</source>
        <translation>Auslenkung der Spitze (mm)</translation>
    </message>
    <message>
        <source>measured, rising</source>
        <translation>gemessen, steigend</translation>
    </message>
    <message>
        <source>measured, falling</source>
        <translation>gemessen, fallend</translation>
    </message>
    <message>
        <source>model before</source>
        <translation>Modell vorher</translation>
    </message>
    <message>
        <source>model after</source>
        <translation>Modell nachher</translation>
    </message>
    <message>
        <source>stiction</source>
        <translation>Haftreibung</translation>
    </message>
    <message>
        <source>stiction band</source>
        <translation>Haftreibungsband</translation>
    </message>
</context>
<context>
    <name>coil::ui::ActuatorWizard</name>
    <message>
        <source>&lt;p&gt;&lt;b&gt;What will move:&lt;/b&gt; all three chambers inflate together from deflated up to %L1 kPa and back down, then each chamber alone and then each pair from %L2 kPa up to %L1 kPa and back, the others held at %L2 kPa: %3 holds, each waited out and averaged over the tracked tip. The robot bends as far as the sweep takes it: keep the workspace clear.&lt;/p&gt;&lt;p&gt;With a plate tracked, the sweep stops short of its swept volume. The sweep never goes above the ceiling, %L4 kPa. Esc or the E-STOP stops everything at once.&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Was sich bewegt:&lt;/b&gt; Alle drei Kammern werden gemeinsam vom entleerten Zustand bis %L1 kPa aufgeblasen und wieder abgelassen, dann jede Kammer allein und danach jedes Kammerpaar von %L2 kPa bis %L1 kPa und zurück, während die übrigen %L2 kPa halten: %3 Haltepunkte, jeder abgewartet und über die getrackte Spitze gemittelt. Der Roboter biegt sich so weit, wie der Durchlauf ihn führt: Halten Sie den Arbeitsraum frei.&lt;/p&gt;&lt;p&gt;Wird eine Platte getrackt, endet der Durchlauf vor ihrem überstrichenen Volumen. Der Durchlauf geht nie über die Obergrenze von %L4 kPa. Esc oder der NOT-HALT stoppt sofort alles.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Actuator sweep to %L1 kPa: all chambers together, then each alone and in pairs</source>
        <translation>Aktor-Durchlauf bis %L1 kPa: alle Kammern gemeinsam, dann jede allein und paarweise</translation>
    </message>
    <message>
        <source>Calibrate the actuator</source>
        <translation>Aktor kalibrieren</translation>
    </message>
    <message>
        <source>Sweep up to</source>
        <translation>Durchlauf bis</translation>
    </message>
    <message>
        <source> kPa</source>
        <translation> kPa</translation>
    </message>
    <message>
        <source>The sweep&apos;s top: from %L1 kPa (enough of the curve above the stiction band) up to the ceiling, %L2 kPa</source>
        <translation>Das obere Ende des Durchlaufs: von %L1 kPa (genug Kurve oberhalb des Haftreibungsbands) bis zur Obergrenze von %L2 kPa</translation>
    </message>
    <message>
        <source>Chamber</source>
        <translation>Kammer</translation>
    </message>
    <message>
        <source>Model</source>
        <translation>Modell</translation>
    </message>
    <message>
        <source>above %L1 kPa</source>
        <translation>über %L1 kPa</translation>
    </message>
    <message>
        <source>below %L1 kPa</source>
        <translation>unter %L1 kPa</translation>
    </message>
    <message>
        <source>%1
max (mm)</source>
        <translation>%1
max. (mm)</translation>
    </message>
    <message>
        <source>%1
max (%)</source>
        <translation>%1
max. (%)</translation>
    </message>
    <message>
        <source>%1
RMS (mm)</source>
        <translation>%1
RMS (mm)</translation>
    </message>
    <message>
        <source>%1
RMS (%)</source>
        <translation>%1
RMS (%)</translation>
    </message>
    <message>
        <source>Chamber %1</source>
        <translation>Kammer %1</translation>
    </message>
    <message>
        <source>before the fit</source>
        <translation>vor der Anpassung</translation>
    </message>
    <message>
        <source>after the fit</source>
        <translation>nach der Anpassung</translation>
    </message>
    <message>
        <source>The fit failed: %1. Nothing can be saved.</source>
        <translation>Die Anpassung ist fehlgeschlagen: %1. Es kann nichts gespeichert werden.</translation>
    </message>
    <message>
        <source>%1 holds in %L2 s of bench time; the chambers vented.</source>
        <translation>%1 Haltepunkte in %L2 s Prüfstandszeit; die Kammern wurden entlüftet.</translation>
    </message>
    <message>
        <source>Open-end correction c per chamber: %1 → %2</source>
        <translation>Offene-Enden-Korrektur c je Kammer: %1 → %2</translation>
    </message>
    <message>
        <source>Deflated length ℓ0 per chamber: %1 → %2 mm</source>
        <translation>Länge entleert ℓ0 je Kammer: %1 → %2 mm</translation>
    </message>
    <message>
        <source>Chamber offset d: %L1 → %L2 mm</source>
        <translation>Kammerabstand d: %L1 → %L2 mm</translation>
    </message>
    <message>
        <source>The tracker&apos;s mounting looks %L1 mm and %L2° off the profile&apos;s trackerToBase: calibrate the tracker too.</source>
        <translation>Die Montage des Trackers scheint %L1 mm und %L2° vom trackerToBase des Profils abzuweichen: Kalibrieren Sie auch den Tracker.</translation>
    </message>
    <message>
        <source>Not offered for saving: %1.</source>
        <translation>Nicht zum Speichern angeboten: %1.</translation>
    </message>
    <message>
        <source>Stiction band per chamber: below %1 → %2 kPa, exponent %3, play in it %4 mm</source>
        <translation>Haftreibungsband je Kammer: unter %1 → %2 kPa, Exponent %3, Spiel darin %4 mm</translation>
    </message>
</context>
<context>
    <name>coil::ui::CalibrationWizard</name>
    <message>
        <source>Starting…</source>
        <translation>Wird gestartet…</translation>
    </message>
    <message>
        <source>Watching the plate before the first hold (%L1 s)…</source>
        <translation>Beobachte die Platte vor dem ersten Haltepunkt (%L1 s)…</translation>
    </message>
    <message>
        <source>Hold %1 of %2 · %L3 s of bench time</source>
        <translation>Haltepunkt %1 von %2 · %L3 s Prüfstandszeit</translation>
    </message>
    <message>
        <source>All %1 holds taken in %L2 s of bench time.</source>
        <translation>Alle %1 Haltepunkte in %L2 s Prüfstandszeit aufgenommen.</translation>
    </message>
    <message>
        <source>Stopped by the E-stop: %1. Nothing was written.</source>
        <translation>Durch den NOT-HALT gestoppt: %1. Es wurde nichts geschrieben.</translation>
    </message>
    <message>
        <source>The run failed: %1. Nothing was written.</source>
        <translation>Der Lauf ist fehlgeschlagen: %1. Es wurde nichts geschrieben.</translation>
    </message>
    <message>
        <source>Cancelled (%1): the chambers hold their pressures. Nothing was written.</source>
        <translation>Abgebrochen (%1): Die Kammern halten ihren Druck. Es wurde nichts geschrieben.</translation>
    </message>
    <message>
        <source>No plate is tracked: the clearance from the tissue was not checked.</source>
        <translation>Keine Platte wird getrackt: Der Abstand zum Gewebe wurde nicht geprüft.</translation>
    </message>
    <message>
        <source>Not saved yet: Save as… writes a new bench profile (never the one the console was started with).</source>
        <translation>Noch nicht gespeichert: Speichern unter… schreibt ein neues Prüfstandsprofil (nie das, mit dem die Konsole gestartet wurde).</translation>
    </message>
    <message>
        <source>Save the calibrated bench profile</source>
        <translation>Kalibriertes Prüfstandsprofil speichern</translation>
    </message>
    <message>
        <source>Bench profile (*.json)</source>
        <translation>Prüfstandsprofil (*.json)</translation>
    </message>
    <message>
        <source>Saved to %1. Start the console with it (--profile) to use it.</source>
        <translation>Gespeichert unter %1. Starten Sie die Konsole damit (--profile), um es zu verwenden.</translation>
    </message>
    <message>
        <source>Not saved: %1</source>
        <translation>Nicht gespeichert: %1</translation>
    </message>
    <message>
        <source>&amp;Start</source>
        <translation>&amp;Starten</translation>
    </message>
    <message>
        <source>&amp;Cancel run</source>
        <translation>Lauf a&amp;bbrechen</translation>
    </message>
    <message>
        <source>End the run where it is: the chambers hold their pressures</source>
        <translation>Den Lauf hier beenden: Die Kammern halten ihren Druck</translation>
    </message>
    <message>
        <source>&amp;Run again</source>
        <translation>&amp;Erneut ausführen</translation>
    </message>
    <message>
        <source>Save &amp;as…</source>
        <translation>Speichern &amp;unter…</translation>
    </message>
    <message>
        <source>C&amp;lose</source>
        <translation>Schl&amp;ießen</translation>
    </message>
    <message>
        <source>Start is not possible now: %1.</source>
        <translation>Start ist jetzt nicht möglich: %1.</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <comment>the emergency stop button: large, at most two short lines</comment>
        <translation>NOT-AUS</translation>
    </message>
    <message>
        <source>Stop every pump now (Esc), from any state</source>
        <translation>Alle Pumpen sofort stoppen (Esc), aus jedem Zustand</translation>
    </message>
</context>
<context>
    <name>coil::ui::DeviceSetupDialog</name>
    <message>
        <source>Pump controller</source>
        <translation>Pumpensteuerung</translation>
    </message>
    <message>
        <source>Tracker</source>
        <translation>Tracker</translation>
    </message>
    <message>
        <source>Torque handle</source>
        <translation>Drehmomentgriff</translation>
    </message>
    <message>
        <source>Motile plate</source>
        <translation>Bewegliche Platte</translation>
    </message>
    <message>
        <source>Testing…</source>
        <translation>Prüft…</translation>
    </message>
    <message>
        <source>Save bench profile</source>
        <translation>Bench-Profil speichern</translation>
    </message>
    <message>
        <source>Bench profile (*.json)</source>
        <translation>Bench-Profil (*.json)</translation>
    </message>
    <message>
        <source>Set up devices</source>
        <translation>Geräte einrichten</translation>
    </message>
    <message>
        <source>Test</source>
        <translation>Testen</translation>
    </message>
    <message>
        <source>Connect this device alone and stream it for a second</source>
        <translation>Nur dieses Gerät verbinden und eine Sekunde lang Daten empfangen</translation>
    </message>
    <message>
        <source>settings, as JSON: {&quot;port&quot;: &quot;/dev/ttyACM0&quot;}</source>
        <translation>Einstellungen als JSON: {&quot;port&quot;: &quot;/dev/ttyACM0&quot;}</translation>
    </message>
    <message>
        <source>The console keeps the bench it started with. A saved profile is used from the next start (coilpilot --profile FILE); run coilpilot probe FILE to check the whole bench first.</source>
        <translation>Die Konsole behält den Aufbau, mit dem sie gestartet wurde. Ein gespeichertes Profil gilt ab dem nächsten Start (coilpilot --profile DATEI); prüfen Sie vorher den ganzen Aufbau mit coilpilot probe DATEI.</translation>
    </message>
    <message>
        <source>Save as…</source>
        <translation>Speichern unter…</translation>
    </message>
    <message>
        <source>Close</source>
        <translation>Schließen</translation>
    </message>
    <message>
        <source>%1: cannot write: %2</source>
        <translation>%1: kann nicht geschrieben werden: %2</translation>
    </message>
    <message>
        <source>Saved to %1. Start the console with it to use these devices.</source>
        <translation>Gespeichert in %1. Starten Sie die Konsole damit, um diese Geräte zu verwenden.</translation>
    </message>
</context>
<context>
    <name>coil::ui::GlProbe</name>
    <message>
        <source>no OpenGL context can be created on the &quot;%1&quot; display platform</source>
        <translation>auf der Anzeigeplattform „%1“ lässt sich kein OpenGL-Kontext anlegen</translation>
    </message>
    <message>
        <source>an OpenGL context was created on &quot;%1&quot; but cannot be made current</source>
        <translation>auf „%1“ wurde ein OpenGL-Kontext angelegt, lässt sich aber nicht aktivieren</translation>
    </message>
</context>
<context>
    <name>coil::ui::GuideViewer</name>
    <message>
        <source>CoilPilot — User guide</source>
        <translation>CoilPilot — Benutzerhandbuch</translation>
    </message>
    <message>
        <source>Search the guide</source>
        <translation>Im Handbuch suchen</translation>
    </message>
    <message>
        <source>%1 is not a page of the guide (it is in the source tree)</source>
        <translation>%1 ist keine Seite des Handbuchs (es liegt im Quellbaum)</translation>
    </message>
    <message>
        <source>Pages: %1</source>
        <translation>Seiten: %1</translation>
    </message>
    <message>
        <source>Pages with &quot;%1&quot;: %2 (Enter finds the next)</source>
        <translation>Seiten mit „%1“: %2 (Eingabe findet die nächste Stelle)</translation>
    </message>
</context>
<context>
    <name>coil::ui::LandmarkImportDialog</name>
    <message>
        <source>not stated in the file; %1 assumed</source>
        <translation>in der Datei nicht angegeben; %1 angenommen</translation>
    </message>
    <message>
        <source>LPS, as stated in the file</source>
        <translation>LPS, wie in der Datei angegeben</translation>
    </message>
    <message>
        <source>%1, as stated in the file; converted to LPS</source>
        <translation>%1, wie in der Datei angegeben; nach LPS umgerechnet</translation>
    </message>
    <message>
        <source>CT fiducials: %1, base fiducials: %2, and their labels do not pair them</source>
        <translation>CT-Passermarken: %1, Basis-Passermarken: %2, und ihre Bezeichnungen ordnen sie einander nicht zu</translation>
    </message>
    <message>
        <source>Import landmarks</source>
        <translation>Landmarken importieren</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt;&lt;br&gt;%2%3 · points: %L4&lt;br&gt;Coordinate system: %5</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;&lt;br&gt;%2%3 · Punkte: %L4&lt;br&gt;Koordinatensystem: %5</translation>
    </message>
    <message>
        <source>Label</source>
        <translation>Bezeichnung</translation>
    </message>
    <message>
        <source>L (mm)</source>
        <translation>L (mm)</translation>
    </message>
    <message>
        <source>P (mm)</source>
        <translation>P (mm)</translation>
    </message>
    <message>
        <source>S (mm)</source>
        <translation>S (mm)</translation>
    </message>
    <message>
        <source>CT → base registration</source>
        <translation>Registrierung CT → Basis</translation>
    </message>
    <message>
        <source>The bench profile&apos;s: %1</source>
        <translation>Die des Bench-Profils: %1</translation>
    </message>
    <message>
        <source>From paired fiducials (CT and base frame):</source>
        <translation>Aus gepaarten Passermarken (CT und Basisrahmen):</translation>
    </message>
    <message>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <source>Fiducials</source>
        <translation>Passermarken</translation>
    </message>
    <message>
        <source>Landmarks (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt)</source>
        <translation>Landmarken (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt)</translation>
    </message>
    <message>
        <source>CT fiducials…</source>
        <translation>CT-Passermarken…</translation>
    </message>
    <message>
        <source>Base fiducials…</source>
        <translation>Basis-Passermarken…</translation>
    </message>
    <message>
        <source>Fit a uniform scale too (similarity)</source>
        <translation>Auch einen einheitlichen Maßstab anpassen (Ähnlichkeit)</translation>
    </message>
    <message>
        <source>Use</source>
        <translation>Verwenden</translation>
    </message>
    <message>
        <source>Fiducial</source>
        <translation>Passermarke</translation>
    </message>
    <message>
        <source>Residual (mm)</source>
        <translation>Residuum (mm)</translation>
    </message>
    <message>
        <source>Save to bench profile…</source>
        <translation>Im Bench-Profil speichern…</translation>
    </message>
    <message>
        <source>Use as the path</source>
        <translation>Als Pfad verwenden</translation>
    </message>
    <message>
        <source>identity (the landmarks are in the base frame)</source>
        <translation>Identität (die Landmarken sind im Basisrahmen)</translation>
    </message>
    <message>
        <source>rotation %L1°, translation (%2, %3, %4) mm%5</source>
        <translation>Drehung %L1°, Verschiebung (%2; %3; %4) mm%5</translation>
    </message>
    <message>
        <source>, scale %L1</source>
        <translation>, Maßstab %L1</translation>
    </message>
    <message>
        <source>%1 · points: %2 (%3)</source>
        <translation>%1 · Punkte: %2 (%3)</translation>
    </message>
    <message>
        <source>%1 · points: %2 (the numbers as written, in the base frame)</source>
        <translation>%1 · Punkte: %2 (die Zahlen wie geschrieben, im Basisrahmen)</translation>
    </message>
    <message>
        <source>Choose the CT fiducials and the same fiducials in the base frame.</source>
        <translation>Wählen Sie die CT-Passermarken und dieselben Passermarken im Basisrahmen.</translation>
    </message>
    <message>
        <source>FRE %L1 mm · fiducials used: %2%3. %4</source>
        <translation>FRE %L1 mm · verwendete Passermarken: %2%3. %4</translation>
    </message>
    <message>
        <source>, left out: %1</source>
        <translation>, ausgelassen: %1</translation>
    </message>
</context>
<context>
    <name>coil::ui::MainWindow</name>
    <message>
        <source>Import landmarks</source>
        <translation>Landmarken importieren</translation>
    </message>
    <message>
        <source>Landmarks (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt *.xyz);;All files (*)</source>
        <translation>Landmarken (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt *.xyz);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Import anatomy</source>
        <translation>Anatomie importieren</translation>
    </message>
    <message>
        <source>Meshes and CT volumes (*.stl *.ply *.obj *.vtp *.vtk *.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz);;All files (*)</source>
        <translation>Netze und CT-Volumen (*.stl *.ply *.obj *.vtp *.vtk *.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Replay session</source>
        <translation>Sitzung wiedergeben</translation>
    </message>
    <message>
        <source>CoilPilot sessions (*.coilsession);;All files (*)</source>
        <translation>CoilPilot-Sitzungen (*.coilsession);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Keyboard</source>
        <translation>Tastatur</translation>
    </message>
    <message>
        <source>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Esc&lt;/b&gt;&lt;/td&gt;&lt;td&gt;E-stop, from any state&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F5 / Space / F6&lt;/b&gt;&lt;/td&gt;&lt;td&gt;start, pause, resume tracing&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;M&lt;/b&gt;&lt;/td&gt;&lt;td&gt;manual contact on or off&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;← → ↑ ↓&lt;/b&gt;&lt;/td&gt;&lt;td&gt;jog the tip across the tool, in the view&apos;s frame&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Page Up / Down&lt;/b&gt;&lt;/td&gt;&lt;td&gt;jog along the tool, toward / away from the tissue&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;+ / −&lt;/b&gt;&lt;/td&gt;&lt;td&gt;jog step larger / smaller&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;X&lt;/b&gt;, then &lt;b&gt;Q/A W/S E/D&lt;/b&gt;&lt;/td&gt;&lt;td&gt;expert: chamber 1, 2, 3 up / down&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;&lt;p&gt;Motion stops when the key is released or the window loses focus.&lt;/p&gt;</source>
        <translation>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Esc&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Not-Aus, aus jedem Zustand&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F5 / Leertaste / F6&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Nachfahren starten, pausieren, fortsetzen&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;M&lt;/b&gt;&lt;/td&gt;&lt;td&gt;manuellen Kontakt ein- oder ausschalten&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;← → ↑ ↓&lt;/b&gt;&lt;/td&gt;&lt;td&gt;die Spitze quer zum Werkzeug verfahren, im Bezugssystem der Ansicht&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Bild auf / ab&lt;/b&gt;&lt;/td&gt;&lt;td&gt;längs des Werkzeugs verfahren, zum Gewebe hin / davon weg&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;+ / −&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Schrittweite größer / kleiner&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;X&lt;/b&gt;, dann &lt;b&gt;Q/A W/S E/D&lt;/b&gt;&lt;/td&gt;&lt;td&gt;Experte: Kammer 1, 2, 3 auf / ab&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;&lt;p&gt;Die Bewegung stoppt, sobald die Taste losgelassen wird oder das Fenster den Fokus verliert.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>About CoilPilot</source>
        <translation>Über CoilPilot</translation>
    </message>
    <message>
        <source>&lt;b&gt;CoilPilot %1&lt;/b&gt;&lt;p&gt;Bench console for a soft robotic catheter that implants coiled anchors into the beating heart.&lt;/p&gt;</source>
        <translation>&lt;b&gt;CoilPilot %1&lt;/b&gt;&lt;p&gt;Bench-Konsole für einen weichen Roboterkatheter, der spiralförmige Anker in das schlagende Herz implantiert.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>CoilPilot — replay of %1</source>
        <translation>CoilPilot — Wiedergabe von %1</translation>
    </message>
    <message>
        <source>CoilPilot</source>
        <translation>CoilPilot</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <translation>NOT-AUS</translation>
    </message>
    <message>
        <source>Stop every pump now (Esc), from any state</source>
        <translation>Alle Pumpen sofort stoppen (Esc), aus jedem Zustand</translation>
    </message>
    <message>
        <source>Reset E-stop</source>
        <translation>Not-Aus zurücksetzen</translation>
    </message>
    <message>
        <source>E-STOP — pumps stopped and latched · make the bench safe, then Reset E-stop</source>
        <translation>NOT-AUS — Pumpen gestoppt und verriegelt · den Aufbau sichern, dann „Not-Aus zurücksetzen“</translation>
    </message>
    <message>
        <source>&amp;Start tracing</source>
        <translation>Nachfahren &amp;starten</translation>
    </message>
    <message>
        <source>&amp;Pause</source>
        <translation>&amp;Pause</translation>
    </message>
    <message>
        <source>&amp;Resume</source>
        <translation>&amp;Fortsetzen</translation>
    </message>
    <message>
        <source>&amp;Manual contact</source>
        <translation>&amp;Manueller Kontakt</translation>
    </message>
    <message>
        <source>E&amp;xpert: chambers</source>
        <translation>E&amp;xperte: Kammern</translation>
    </message>
    <message>
        <source>Control</source>
        <translation>Steuerung</translation>
    </message>
    <message>
        <source>Front</source>
        <translation>Vorne</translation>
    </message>
    <message>
        <source>Top</source>
        <translation>Oben</translation>
    </message>
    <message>
        <source>Along tool</source>
        <translation>Werkzeugachse</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>Import &amp;landmarks…</source>
        <translation>&amp;Landmarken importieren…</translation>
    </message>
    <message>
        <source>Import &amp;anatomy…</source>
        <translation>&amp;Anatomie importieren…</translation>
    </message>
    <message>
        <source>&amp;Measure implants…</source>
        <translation>Implantate &amp;vermessen…</translation>
    </message>
    <message>
        <source>&amp;Replay session…</source>
        <translation>Sitzung &amp;wiedergeben…</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>&amp;Control</source>
        <translation>&amp;Steuerung</translation>
    </message>
    <message>
        <source>&amp;Vent chambers</source>
        <translation>Kammern &amp;entlüften</translation>
    </message>
    <message>
        <source>Every chamber to zero at the controller&apos;s safe rate (the robot at rest)</source>
        <translation>Alle Kammern mit der sicheren Rate der Steuerung auf null (der Roboter in Ruhe)</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <source>&amp;Reset view</source>
        <translation>Ansicht &amp;zurücksetzen</translation>
    </message>
    <message>
        <source>&amp;Language</source>
        <translation>&amp;Sprache</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>&amp;Hilfe</translation>
    </message>
    <message>
        <source>&amp;Keyboard</source>
        <translation>&amp;Tastatur</translation>
    </message>
    <message>
        <source>&amp;About CoilPilot</source>
        <translation>Ü&amp;ber CoilPilot</translation>
    </message>
    <message>
        <source>Close the loop on projected target %1, then contact by keyboard</source>
        <translation>Den Regelkreis auf das projizierte Ziel %1 schließen, dann Kontakt per Tastatur</translation>
    </message>
    <message>
        <source>Abort</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Stop the procedure: SAFE HOLD, no motion until checked again</source>
        <translation>Den Ablauf stoppen: SICHERER HALT, keine Bewegung bis zur erneuten Prüfung</translation>
    </message>
    <message>
        <source>Turn handle (sim)</source>
        <translation>Griff drehen (Sim.)</translation>
    </message>
    <message>
        <source>On the simulated bench: the operator&apos;s hands turning the delivery handle</source>
        <translation>Am simulierten Aufbau: die Hände des Bedieners drehen den Einführgriff</translation>
    </message>
    <message>
        <source>Device</source>
        <translation>Gerät</translation>
    </message>
    <message>
        <source>State</source>
        <translation>Zustand</translation>
    </message>
    <message>
        <source>Detail</source>
        <translation>Detail</translation>
    </message>
    <message>
        <source>Procedure</source>
        <translation>Ablauf</translation>
    </message>
    <message>
        <source>Devices</source>
        <translation>Geräte</translation>
    </message>
    <message>
        <source>Tip error</source>
        <translation>Spitzenfehler</translation>
    </message>
    <message>
        <source>Handle torque</source>
        <translation>Griffdrehmoment</translation>
    </message>
    <message>
        <source>Messages</source>
        <translation>Meldungen</translation>
    </message>
    <message>
        <source>kPa</source>
        <translation>kPa</translation>
    </message>
    <message>
        <source>set 1</source>
        <translation>Soll 1</translation>
    </message>
    <message>
        <source>set 2</source>
        <translation>Soll 2</translation>
    </message>
    <message>
        <source>set 3</source>
        <translation>Soll 3</translation>
    </message>
    <message>
        <source>chamber 1</source>
        <translation>Kammer 1</translation>
    </message>
    <message>
        <source>chamber 2</source>
        <translation>Kammer 2</translation>
    </message>
    <message>
        <source>chamber 3</source>
        <translation>Kammer 3</translation>
    </message>
    <message>
        <source>mm</source>
        <translation>mm</translation>
    </message>
    <message>
        <source>tip error</source>
        <translation>Spitzenfehler</translation>
    </message>
    <message>
        <source>N·mm</source>
        <translation>N·mm</translation>
    </message>
    <message>
        <source>torque</source>
        <translation>Moment</translation>
    </message>
    <message>
        <source>preload</source>
        <translation>Vorspannung</translation>
    </message>
    <message>
        <source>expected peak</source>
        <translation>erw. Spitze</translation>
    </message>
    <message>
        <source>REPLAY — %1 · a recorded session: nothing here moves the robot</source>
        <translation>WIEDERGABE — %1 · eine aufgezeichnete Sitzung: nichts hier bewegt den Roboter</translation>
    </message>
    <message>
        <source>Replay</source>
        <translation>Wiedergabe</translation>
    </message>
    <message>
        <source>Path</source>
        <translation>Pfad</translation>
    </message>
    <message>
        <source>Goals</source>
        <translation>Sollpunkte</translation>
    </message>
    <message>
        <source>Step</source>
        <translation>Schritt</translation>
    </message>
    <message>
        <source>Next</source>
        <translation>Als Nächstes</translation>
    </message>
    <message>
        <source>Tip</source>
        <translation>Spitze</translation>
    </message>
    <message>
        <source>Anchor</source>
        <translation>Anker</translation>
    </message>
    <message>
        <source>Contact</source>
        <translation>Kontakt</translation>
    </message>
    <message>
        <source>%1 (recorded)</source>
        <translation>%1 (aufgezeichnet)</translation>
    </message>
    <message>
        <source>no path</source>
        <translation>kein Pfad</translation>
    </message>
    <message>
        <source>step %L1 mm</source>
        <translation>Schritt %L1 mm</translation>
    </message>
    <message>
        <source>IDLE</source>
        <translation>LEERLAUF</translation>
    </message>
    <message>
        <source>AUTO</source>
        <translation>AUTO</translation>
    </message>
    <message>
        <source>MANUAL</source>
        <translation>MANUELL</translation>
    </message>
    <message>
        <source>HOLD</source>
        <translation>HALTEN</translation>
    </message>
    <message>
        <source>SAFE HOLD</source>
        <translation>SICHERER HALT</translation>
    </message>
    <message>
        <source>Idle</source>
        <comment>anchor procedure state</comment>
        <translation>Leerlauf</translation>
    </message>
    <message>
        <source>Ready</source>
        <comment>anchor procedure state</comment>
        <translation>Bereit</translation>
    </message>
    <message>
        <source>Planned</source>
        <comment>anchor procedure state</comment>
        <translation>Geplant</translation>
    </message>
    <message>
        <source>Load</source>
        <comment>anchor procedure state</comment>
        <translation>Laden</translation>
    </message>
    <message>
        <source>Navigate</source>
        <comment>anchor procedure state</comment>
        <translation>Navigieren</translation>
    </message>
    <message>
        <source>Contact</source>
        <comment>anchor procedure state</comment>
        <translation>Kontakt</translation>
    </message>
    <message>
        <source>Implant</source>
        <comment>anchor procedure state</comment>
        <translation>Implantieren</translation>
    </message>
    <message>
        <source>Verify</source>
        <comment>anchor procedure state</comment>
        <translation>Prüfen</translation>
    </message>
    <message>
        <source>Done</source>
        <comment>anchor procedure state</comment>
        <translation>Fertig</translation>
    </message>
    <message>
        <source>Safe hold</source>
        <comment>anchor procedure state</comment>
        <translation>Sicherer Halt</translation>
    </message>
    <message>
        <source>disconnected</source>
        <translation>getrennt</translation>
    </message>
    <message>
        <source>connected</source>
        <translation>verbunden</translation>
    </message>
    <message>
        <source>streaming</source>
        <translation>sendet</translation>
    </message>
    <message>
        <source>fault</source>
        <translation>Fehler</translation>
    </message>
    <message>
        <source>Check bench</source>
        <translation>Aufbau prüfen</translation>
    </message>
    <message>
        <source>Plan anchors</source>
        <translation>Anker planen</translation>
    </message>
    <message>
        <source>Load anchor 1</source>
        <translation>Anker 1 laden</translation>
    </message>
    <message>
        <source>Navigate</source>
        <translation>Navigieren</translation>
    </message>
    <message>
        <source>Navigating…</source>
        <translation>Navigiert…</translation>
    </message>
    <message>
        <source>Implant</source>
        <translation>Implantieren</translation>
    </message>
    <message>
        <source>Turn the handle…</source>
        <translation>Griff drehen…</translation>
    </message>
    <message>
        <source>Finish</source>
        <translation>Abschließen</translation>
    </message>
    <message>
        <source>Load anchor %1</source>
        <translation>Anker %1 laden</translation>
    </message>
    <message>
        <source>New run</source>
        <translation>Neuer Durchlauf</translation>
    </message>
    <message>
        <source>%1 of %2 → target %3 · %4</source>
        <translation>%1 von %2 → Ziel %3 · %4</translation>
    </message>
    <message>
        <source>Done · anchors implanted: %1</source>
        <translation>Fertig · implantierte Anker: %1</translation>
    </message>
    <message>
        <source> · preload reached</source>
        <translation> · Vorspannung erreicht</translation>
    </message>
    <message>
        <source> · %L1 N·mm</source>
        <translation> · %L1 N·mm</translation>
    </message>
    <message>
        <source>plate not tracked</source>
        <translation>Platte nicht erfasst</translation>
    </message>
    <message>
        <source>in contact · about %L1 N</source>
        <translation>in Kontakt · etwa %L1 N</translation>
    </message>
    <message>
        <source>%L1 mm clear</source>
        <translation>%L1 mm Abstand</translation>
    </message>
    <message>
        <source>ANCHOR %1 IMPLANTED</source>
        <translation>ANKER %1 IMPLANTIERT</translation>
    </message>
    <message>
        <source>tracker — Hz</source>
        <translation>Tracker — Hz</translation>
    </message>
    <message>
        <source>Ready</source>
        <translation>Bereit</translation>
    </message>
    <message>
        <source>Start tracing, or go to a target</source>
        <translation>Nachfahren starten oder ein Ziel anfahren</translation>
    </message>
    <message>
        <source>no tracker data</source>
        <translation>keine Trackerdaten</translation>
    </message>
    <message>
        <source>tracker %L1 Hz</source>
        <translation>Tracker %L1 Hz</translation>
    </message>
    <message>
        <source>%L1 fps</source>
        <translation>%L1 B/s</translation>
    </message>
    <message>
        <source>Closing on target %1</source>
        <translation>Regelt auf Ziel %1</translation>
    </message>
    <message>
        <source>Manual contact follows on arrival</source>
        <translation>Bei Ankunft folgt der manuelle Kontakt</translation>
    </message>
    <message>
        <source>Tracing goal %1 of %2</source>
        <translation>Nachfahren: Sollpunkt %1 von %2</translation>
    </message>
    <message>
        <source>Pause (Space) to stop</source>
        <translation>Pause (Leertaste) zum Anhalten</translation>
    </message>
    <message>
        <source>Expert: single chambers</source>
        <translation>Experte: einzelne Kammern</translation>
    </message>
    <message>
        <source>Manual contact</source>
        <translation>Manueller Kontakt</translation>
    </message>
    <message>
        <source>Q/A, W/S, E/D drive chambers 1, 2, 3</source>
        <translation>Q/A, W/S, E/D steuern die Kammern 1, 2, 3</translation>
    </message>
    <message>
        <source>Jog: arrows, Page Up/Down</source>
        <translation>Verfahren: Pfeiltasten, Bild auf/ab</translation>
    </message>
    <message>
        <source>Holding</source>
        <translation>Hält</translation>
    </message>
    <message>
        <source>Safe hold</source>
        <translation>Sicherer Halt</translation>
    </message>
    <message>
        <source>See the messages, fix the cause, then Reset</source>
        <translation>Meldungen lesen, die Ursache beheben, dann zurücksetzen</translation>
    </message>
    <message>
        <source>Make the bench safe, then Reset E-stop</source>
        <translation>Den Aufbau sichern, dann „Not-Aus zurücksetzen“</translation>
    </message>
    <message>
        <source>loop — Hz</source>
        <translation>Regelung — Hz</translation>
    </message>
    <message>
        <source> · EXPERT</source>
        <translation> · EXPERTE</translation>
    </message>
    <message>
        <source>MANUAL · EXPERT — Q/A W/S E/D: chambers 1–3 · Esc: E-STOP</source>
        <translation>MANUELL · EXPERTE — Q/A W/S E/D: Kammern 1–3 · Esc: NOT-AUS</translation>
    </message>
    <message>
        <source>MANUAL CONTACT — arrows: across the tool · PgUp/PgDn: along it · +/−: step · Esc: E-STOP</source>
        <translation>MANUELLER KONTAKT — Pfeile: quer zum Werkzeug · Bild auf/ab: längs · +/−: Schritt · Esc: NOT-AUS</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <comment>the emergency stop button: large, at most two short lines</comment>
        <translation>NOT-AUS</translation>
    </message>
    <message>
        <source>%L1 landmarks, %L2 points, %L3 mm</source>
        <translation>%L1 Landmarken · %L2 Punkte · %L3 mm</translation>
    </message>
    <message>
        <source>Set up &amp;devices…</source>
        <translation>&amp;Geräte einrichten…</translation>
    </message>
    <message>
        <source>stand-off </source>
        <translation>Abstand </translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>stand-off: as drawn</source>
        <translation>Abstand: wie geplant</translation>
    </message>
    <message>
        <source>Trace this far clear of the plate&apos;s swept volume: the path moves along the plate&apos;s normal at Start (0: as drawn)</source>
        <translation>Mit diesem Abstand zum überstrichenen Volumen der Platte nachfahren: der Pfad wird beim Start entlang der Plattennormale verschoben (0: wie geplant)</translation>
    </message>
    <message>
        <source>Clearance</source>
        <translation>Freiraum</translation>
    </message>
    <message>
        <source>watching the plate…</source>
        <translation>Platte wird beobachtet…</translation>
    </message>
    <message>
        <source>unchecked: no plate</source>
        <translation>ungeprüft: keine Platte</translation>
    </message>
    <message>
        <source>clear by %L1 mm</source>
        <translation>frei mit %L1 mm</translation>
    </message>
    <message>
        <source>%L1 clear</source>
        <translation>%L1 frei</translation>
    </message>
    <message>
        <source>%L1 within %L2 mm</source>
        <translation>%L1 näher als %L2 mm</translation>
    </message>
    <message>
        <source>%L1 inside</source>
        <translation>%L1 im Volumen</translation>
    </message>
    <message>
        <source>Too close to the tissue</source>
        <translation>Zu nah am Gewebe</translation>
    </message>
    <message>
        <source>Tracing was refused: the path comes too close to the plate&apos;s swept volume. Trace anyway, allowing contact?</source>
        <translation>Nachfahren abgelehnt: der Pfad kommt dem von der Platte überstrichenen Volumen zu nahe. Trotzdem nachfahren und Kontakt zulassen?</translation>
    </message>
    <message>
        <source>Going to target %1 was refused: it is too close to the plate&apos;s swept volume. Go anyway, allowing contact?</source>
        <translation>Anfahren von Ziel %1 abgelehnt: es liegt zu nah am von der Platte überstrichenen Volumen. Trotzdem anfahren und Kontakt zulassen?</translation>
    </message>
    <message>
        <source>Trace anyway</source>
        <translation>Trotzdem nachfahren</translation>
    </message>
    <message>
        <source>Go anyway</source>
        <translation>Trotzdem anfahren</translation>
    </message>
    <message>
        <source>&amp;Calibrate</source>
        <translation>&amp;Kalibrieren</translation>
    </message>
    <message>
        <source>&amp;Actuator…</source>
        <translation>&amp;Aktor…</translation>
    </message>
    <message>
        <source>Sweep the chambers with the tip tracked and fit the balloon constants (the paper&apos;s Fig. 3c)</source>
        <translation>Die Kammern bei getrackter Spitze durchfahren und die Ballonkonstanten anpassen (Abb. 3c der Veröffentlichung)</translation>
    </message>
    <message>
        <source>&amp;Tracker…</source>
        <translation>&amp;Tracker…</translation>
    </message>
    <message>
        <source>Move through poses and register the tracker to the robot (trackerToBase)</source>
        <translation>Posen anfahren und den Tracker zum Roboter registrieren (trackerToBase)</translation>
    </message>
    <message>
        <source>T&amp;orque…</source>
        <translation>Dreh&amp;moment…</translation>
    </message>
    <message>
        <source>Capture the handle&apos;s counts against a reference torque and fit the counts-to-torque calibration</source>
        <translation>Die Zählwerte des Griffs gegen ein Referenzdrehmoment aufnehmen und die Kalibrierung von Zählwerten zu Drehmoment anpassen</translation>
    </message>
    <message>
        <source>Export report into</source>
        <translation>Bericht exportieren nach</translation>
    </message>
    <message>
        <source>&amp;Export report…</source>
        <translation>Be&amp;richt exportieren…</translation>
    </message>
    <message>
        <source>A page of the session&apos;s figures (HTML, PNG, SVG and JSON) in a folder of its own</source>
        <translation>Eine Seite mit den Abbildungen der Sitzung (HTML, PNG, SVG und JSON) in einem eigenen Ordner</translation>
    </message>
    <message>
        <source>Anatomy in &amp;full detail</source>
        <translation>Anatomie in &amp;voller Auflösung</translation>
    </message>
    <message>
        <source>Draw every triangle of the anatomy mesh (the frames per second in the status bar show what it costs); off: reduced for display on import</source>
        <translation>Jedes Dreieck des Anatomienetzes zeichnen (die Bilder pro Sekunde in der Statusleiste zeigen, was es kostet); aus: beim Import für die Anzeige reduziert</translation>
    </message>
    <message>
        <source>Resume (F6): tracing from goal %1 of %2</source>
        <translation>Fortsetzen (F6): Nachfahren ab Sollpunkt %1 von %2</translation>
    </message>
    <message>
        <source>Resume (F6): closing on target %1</source>
        <translation>Fortsetzen (F6): Anfahren von Ziel %1</translation>
    </message>
    <message>
        <source>Resume (F6): back to manual contact</source>
        <translation>Fortsetzen (F6): zurück zum manuellen Kontakt</translation>
    </message>
    <message>
        <source>Nothing to resume: start again, or go to a target</source>
        <translation>Nichts fortzusetzen: neu starten oder ein Ziel anfahren</translation>
    </message>
    <message>
        <source>Venting: the window closes when every chamber is at rest</source>
        <translation>Entlüften: das Fenster schließt sich, wenn alle Kammern in Ruhe sind</translation>
    </message>
    <message>
        <source>&amp;User guide</source>
        <translation>Benutzer&amp;handbuch</translation>
    </message>
    <message>
        <source>&amp;Close replay</source>
        <translation>Wiedergabe &amp;schließen</translation>
    </message>
    <message>
        <source>&amp;Panels</source>
        <translation>&amp;Bereiche</translation>
    </message>
    <message>
        <source>Re&amp;set layout</source>
        <translation>&amp;Anordnung zurücksetzen</translation>
    </message>
    <message>
        <source>Every panel back, in its first place and size for this screen</source>
        <translation>Alle Bereiche an ihren ursprünglichen Platz und in ihre ursprüngliche Größe für diesen Bildschirm zurücksetzen</translation>
    </message>
    <message>
        <source>Chamber pressures</source>
        <translation>Kammerdrücke</translation>
    </message>
    <message>
        <source>dashed: set point</source>
        <translation>gestrichelt: Sollwert</translation>
    </message>
    <message>
        <source>Go to target</source>
        <translation>Ziel anfahren</translation>
    </message>
    <message>
        <source>%v / %m · paused</source>
        <translation>%v / %m · pausiert</translation>
    </message>
    <message>
        <source>%v / %m · stopped</source>
        <translation>%v / %m · gestoppt</translation>
    </message>
    <message>
        <source>%v / %m · done</source>
        <translation>%v / %m · fertig</translation>
    </message>
    <message>
        <source>loop %L1 Hz</source>
        <translation>Regelung %L1 Hz</translation>
    </message>
    <message>
        <source>%1 · %L2 missed/min</source>
        <translation>%1 · %L2 verpasst/min</translation>
    </message>
    <message>
        <source>p99 lateness %L1 ms</source>
        <translation>p99-Verspätung %L1 ms</translation>
    </message>
    <message>
        <source>(%L1, %L2, %L3) mm</source>
        <translation>(%L1; %L2; %L3) mm</translation>
    </message>
    <message>
        <source>Jog by keyboard; %L1 mm sideways on the plate per mm along the tool</source>
        <translation>Per Tastatur verfahren; %L1 mm seitlich auf der Platte je mm längs des Werkzeugs</translation>
    </message>
    <message>
        <source>Sess&amp;ions…</source>
        <translation>S&amp;itzungen…</translation>
    </message>
    <message>
        <source>model c ×%L1 ×%L2 ×%L3</source>
        <translation>Modell c ×%L1 ×%L2 ×%L3</translation>
    </message>
    <message>
        <source>The controller&apos;s model as learnt from the tracked tip (planner.adaptation), beside the profile&apos;s:</source>
        <translation>Das Modell des Reglers, wie es aus der gemessenen Spitze gelernt wurde (planner.adaptation), neben dem des Profils:</translation>
    </message>
    <message>
        <source>chamber %1: open-end correction c ×%L2 of the profile&apos;s, deflated length ℓ0 %3%L4 mm</source>
        <translation>Kammer %1: Endkorrektur c ×%L2 der des Profils, entleerte Länge ℓ0 %3%L4 mm</translation>
    </message>
    <message>
        <source>tip offset (%L1, %L2, %L3) mm</source>
        <translation>Versatz der Spitze (%L1; %L2; %L3) mm</translation>
    </message>
</context>
<context>
    <name>coil::ui::MeasureDialog</name>
    <message>
        <source>Open</source>
        <translation>Öffnen</translation>
    </message>
    <message>
        <source>Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp)</source>
        <translation>Bilder (*.png *.jpg *.jpeg *.tif *.tiff *.bmp)</translation>
    </message>
    <message>
        <source>Targets (*.json)</source>
        <translation>Ziele (*.json)</translation>
    </message>
    <message>
        <source>Calibration (*.json)</source>
        <translation>Kalibrierung (*.json)</translation>
    </message>
    <message>
        <source>Save report</source>
        <translation>Bericht speichern</translation>
    </message>
    <message>
        <source>JSON (*.json)</source>
        <translation>JSON (*.json)</translation>
    </message>
    <message>
        <source>Save overlay</source>
        <translation>Überlagerung speichern</translation>
    </message>
    <message>
        <source>PNG (*.png)</source>
        <translation>PNG (*.png)</translation>
    </message>
    <message>
        <source>Measure implants</source>
        <translation>Implantate vermessen</translation>
    </message>
    <message>
        <source>Photo</source>
        <translation>Foto</translation>
    </message>
    <message>
        <source>a top view of the plate with the ArUco marker</source>
        <translation>eine Draufsicht der Platte mit dem ArUco-Marker</translation>
    </message>
    <message>
        <source>Marker side</source>
        <translation>Markerseite</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>Plan targets</source>
        <translation>Geplante Ziele</translation>
    </message>
    <message>
        <source>optional: targets from the plan (coilpilot.targets/1)</source>
        <translation>optional: Ziele aus dem Plan (coilpilot.targets/1)</translation>
    </message>
    <message>
        <source>Calibration</source>
        <translation>Kalibrierung</translation>
    </message>
    <message>
        <source>optional: the camera&apos;s calibration (coilpilot.camera/1)</source>
        <translation>optional: die Kalibrierung der Kamera (coilpilot.camera/1)</translation>
    </message>
    <message>
        <source>Open…</source>
        <translation>Öffnen…</translation>
    </message>
    <message>
        <source>Measuring…</source>
        <translation>Misst…</translation>
    </message>
    <message>
        <source>Measure</source>
        <translation>Messen</translation>
    </message>
    <message>
        <source>Anchor</source>
        <translation>Anker</translation>
    </message>
    <message>
        <source>Target</source>
        <translation>Ziel</translation>
    </message>
    <message>
        <source>Error (mm)</source>
        <translation>Fehler (mm)</translation>
    </message>
    <message>
        <source>Anchor x, y (mm)</source>
        <translation>Anker x; y (mm)</translation>
    </message>
    <message>
        <source>Target x, y (mm)</source>
        <translation>Ziel x; y (mm)</translation>
    </message>
    <message>
        <source>Save report…</source>
        <translation>Bericht speichern…</translation>
    </message>
    <message>
        <source>Save overlay…</source>
        <translation>Überlagerung speichern…</translation>
    </message>
    <message>
        <source>Anchors implanted in this session: %1. The measurement is kept with them.</source>
        <translation>In dieser Sitzung implantierte Anker: %1. Die Messung wird mit ihnen gespeichert.</translation>
    </message>
    <message>
        <source>No anchors implanted in this session yet.</source>
        <translation>In dieser Sitzung wurden noch keine Anker implantiert.</translation>
    </message>
    <message>
        <source>Choose a photo of the plate first.</source>
        <translation>Wählen Sie zuerst ein Foto der Platte.</translation>
    </message>
    <message>
        <source>No photo measured yet.</source>
        <translation>Noch kein Foto vermessen.</translation>
    </message>
    <message>
        <source>No measurement.</source>
        <translation>Keine Messung.</translation>
    </message>
    <message>
        <source>Anchors: %1 · targets: %2 (%3). Error mean %4 mm, median %5, min %6, max %7. Anchors unmatched: %8.</source>
        <translation>Anker: %1 · Ziele: %2 (%3). Fehler Mittel %4 mm, Median %5, Min. %6, Max. %7. Nicht zugeordnete Anker: %8.</translation>
    </message>
    <message>
        <source>targets from the plan</source>
        <translation>Ziele aus dem Plan</translation>
    </message>
    <message>
        <source>targets from the photo</source>
        <translation>Ziele aus dem Foto</translation>
    </message>
    <message>
        <source>%1, %2</source>
        <comment>x, y</comment>
        <extracomment>a point on the plate, x and y; German and Spanish write decimal commas, so not &quot;, &quot;</extracomment>
        <translation>%1; %2</translation>
    </message>
    <message>
        <source>Show diagnostics…</source>
        <translation>Diagnose anzeigen…</translation>
    </message>
    <message>
        <source>Measurement diagnostics</source>
        <translation>Diagnose der Messung</translation>
    </message>
    <message>
        <source>Candidates</source>
        <translation>Kandidaten</translation>
    </message>
    <message>
        <source>Top view</source>
        <translation>Draufsicht</translation>
    </message>
    <message>
        <source>Search</source>
        <translation>Suche</translation>
    </message>
    <message>
        <source>Top view (px)</source>
        <translation>Draufsicht (px)</translation>
    </message>
    <message>
        <source>Plate (mm)</source>
        <translation>Platte (mm)</translation>
    </message>
    <message>
        <source>Area (mm²)</source>
        <translation>Fläche (mm²)</translation>
    </message>
    <message>
        <source>Contrast (grey levels)</source>
        <translation>Kontrast (Graustufen)</translation>
    </message>
    <message>
        <source>Reason</source>
        <translation>Grund</translation>
    </message>
    <message>
        <source>Rejected (%1)</source>
        <translation>Verworfen (%1)</translation>
    </message>
    <message>
        <source>Actual pixels (scroll)</source>
        <translation>Echte Pixel (scrollen)</translation>
    </message>
</context>
<context>
    <name>coil::ui::MessageLogModel</name>
    <message>
        <source>info</source>
        <translation>Info</translation>
    </message>
    <message>
        <source>warning</source>
        <translation>Warnung</translation>
    </message>
    <message>
        <source>error</source>
        <translation>Fehler</translation>
    </message>
    <message>
        <source>Time</source>
        <translation>Zeit</translation>
    </message>
    <message>
        <source>Level</source>
        <translation>Stufe</translation>
    </message>
    <message>
        <source>Message</source>
        <translation>Meldung</translation>
    </message>
</context>
<context>
    <name>coil::ui::ReplayBar</name>
    <message>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>Abspielen</translation>
    </message>
    <message>
        <source>Play or pause (Space)</source>
        <translation>Abspielen oder pausieren (Leertaste)</translation>
    </message>
    <message>
        <source>◀ Event</source>
        <translation>◀ Ereignis</translation>
    </message>
    <message>
        <source>Event ▶</source>
        <translation>Ereignis ▶</translation>
    </message>
    <message>
        <source>Drag to scrub through the session</source>
        <translation>Ziehen, um durch die Sitzung zu spulen</translation>
    </message>
    <message>
        <source>Jump to a recorded event</source>
        <translation>Zu einem aufgezeichneten Ereignis springen</translation>
    </message>
    <message>
        <source>%L1×</source>
        <comment>playback speed</comment>
        <translation>%L1×</translation>
    </message>
    <message>
        <source>Playback speed; the session&apos;s own time runs at this rate</source>
        <translation>Wiedergabegeschwindigkeit; die Zeit der Sitzung läuft mit diesem Faktor</translation>
    </message>
</context>
<context>
    <name>coil::ui::SceneView</name>
    <message>
        <source>&lt;h2&gt;3D view unavailable&lt;/h2&gt;&lt;p&gt;%1.&lt;/p&gt;&lt;p&gt;The console works without it; run it on a display with OpenGL (for example under Xvfb with Mesa) to see the robot.&lt;/p&gt;</source>
        <translation>&lt;h2&gt;3D-Ansicht nicht verfügbar&lt;/h2&gt;&lt;p&gt;%1.&lt;/p&gt;&lt;p&gt;Die Konsole funktioniert auch ohne sie; starten Sie sie auf einer Anzeige mit OpenGL (zum Beispiel unter Xvfb mit Mesa), um den Roboter zu sehen.&lt;/p&gt;</translation>
    </message>
</context>
<context>
    <name>coil::ui::SessionsDialog</name>
    <message>
        <source>Sessions</source>
        <translation>Sitzungen</translation>
    </message>
    <message>
        <source>Started</source>
        <translation>Begonnen</translation>
    </message>
    <message>
        <source>Runs</source>
        <translation>Läufe</translation>
    </message>
    <message>
        <source>Length</source>
        <translation>Dauer</translation>
    </message>
    <message>
        <source>Size</source>
        <translation>Größe</translation>
    </message>
    <message>
        <source>File</source>
        <translation>Datei</translation>
    </message>
    <message>
        <source>Delete chosen…</source>
        <translation>Ausgewählte löschen…</translation>
    </message>
    <message>
        <source>Delete sessions</source>
        <translation>Sitzungen löschen</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>unbekannt</translation>
    </message>
    <message>
        <source>%1 (recording now)</source>
        <translation>%1 (wird aufgezeichnet)</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>1 session</source>
        <translation>1 Sitzung</translation>
    </message>
    <message>
        <source>%1 sessions</source>
        <translation>%1 Sitzungen</translation>
    </message>
    <message>
        <source>Delete %1 (%2)? They cannot be replayed or reported afterwards.</source>
        <translation>%1 (%2) löschen? Sie lassen sich danach weder wiedergeben noch berichten.</translation>
    </message>
    <message>
        <source>unreadable</source>
        <translation>nicht lesbar</translation>
    </message>
    <message>
        <source>%1 in %2, %3 in all; %4 free on its disk.</source>
        <translation>%1 in %2, %3 insgesamt; %4 frei auf dem Datenträger.</translation>
    </message>
    <message>
        <source>Deleted: %1.</source>
        <translation>Gelöscht: %1.</translation>
    </message>
    <message>
        <source>Deleted: %1; not deleted: %2</source>
        <translation>Gelöscht: %1; nicht gelöscht: %2</translation>
    </message>
</context>
<context>
    <name>coil::ui::StripChart</name>
    <message>
        <source>last %L1 s</source>
        <translation>letzte %L1 s</translation>
    </message>
</context>
<context>
    <name>coil::ui::SweepPlot</name>
    <message>
        <source>swept pressure (kPa)</source>
        <translation>durchfahrener Druck (kPa)</translation>
    </message>
    <message>
        <source>tip displacement (mm)</source>
        <translation>Auslenkung der Spitze (mm)</translation>
    </message>
    <message>
        <source>all chambers</source>
        <translation>alle Kammern</translation>
    </message>
    <message>
        <source>chamber 1</source>
        <translation>Kammer 1</translation>
    </message>
    <message>
        <source>chamber 2</source>
        <translation>Kammer 2</translation>
    </message>
    <message>
        <source>chamber 3</source>
        <translation>Kammer 3</translation>
    </message>
    <message>
        <source>chambers 2+3</source>
        <translation>Kammern 2+3</translation>
    </message>
    <message>
        <source>chambers 1+3</source>
        <translation>Kammern 1+3</translation>
    </message>
    <message>
        <source>chambers 1+2</source>
        <translation>Kammern 1+2</translation>
    </message>
</context>
<context>
    <name>coil::ui::TipMap</name>
    <message>
        <source>x in the base frame (mm)</source>
        <translation>x im Basis-Koordinatensystem (mm)</translation>
    </message>
    <message>
        <source>y (mm)</source>
        <translation>y (mm)</translation>
    </message>
    <message>
        <source>planned (model)</source>
        <translation>geplant (Modell)</translation>
    </message>
    <message>
        <source>model tip</source>
        <translation>Spitze laut Modell</translation>
    </message>
    <message>
        <source>tracked tip</source>
        <translation>getrackte Spitze</translation>
    </message>
</context>
<context>
    <name>coil::ui::TorquePlot</name>
    <message>
        <source>Hall counts (ADC counts)</source>
        <translation>Hall-Zählwerte (ADC-Zählwerte)</translation>
    </message>
    <message>
        <source>reference torque (N·mm)</source>
        <translation>Referenzdrehmoment (N·mm)</translation>
    </message>
    <message>
        <source>captured pairs</source>
        <translation>aufgenommene Paare</translation>
    </message>
    <message>
        <source>fit, degree %1</source>
        <translation>Anpassung, Grad %1</translation>
    </message>
    <message>
        <source>tissue preload</source>
        <translation>Vorspannung im Gewebe</translation>
    </message>
</context>
<context>
    <name>coil::ui::TorqueWizard</name>
    <message>
        <source>choose the reference file first</source>
        <translation>wählen Sie zuerst die Referenzdatei</translation>
    </message>
    <message>
        <source>Capturing: the handle settles, then its counts are averaged over a steady hold…</source>
        <translation>Aufnahme läuft: Der Griff kommt zur Ruhe, dann werden seine Zählwerte über einen ruhigen Haltepunkt gemittelt…</translation>
    </message>
    <message>
        <source>Not captured: %1</source>
        <translation>Nicht aufgenommen: %1</translation>
    </message>
    <message>
        <source>Captured: %1 ± %2 counts at %3 N·mm.</source>
        <translation>Aufgenommen: %1 ± %2 Zählwerte bei %3 N·mm.</translation>
    </message>
    <message>
        <source>sensor</source>
        <translation>Sensor</translation>
    </message>
    <message>
        <source>file</source>
        <translation>Datei</translation>
    </message>
    <message>
        <source>typed</source>
        <translation>eingegeben</translation>
    </message>
    <message>
        <source>Degree %1 over %2 pairs: RMS residual %3 N·mm, max %4 N·mm; monotonic over the range.</source>
        <translation>Grad %1 über %2 Paare: RMS-Residuum %3 N·mm, max. %4 N·mm; monoton über den Bereich.</translation>
    </message>
    <message>
        <source>The range, %1 to %2 N·mm, covers the tissue preload (%3 N·mm).</source>
        <translation>Der Bereich, %1 bis %2 N·mm, deckt die Vorspannung im Gewebe (%3 N·mm) ab.</translation>
    </message>
    <message>
        <source>The range, %1 to %2 N·mm, does not cover the tissue preload (%3 N·mm).</source>
        <translation>Der Bereich, %1 bis %2 N·mm, deckt die Vorspannung im Gewebe (%3 N·mm) nicht ab.</translation>
    </message>
    <message>
        <source>No pairs yet: capture holds from no torque to past the tissue preload (%1 N·mm).</source>
        <translation>Noch keine Paare: Nehmen Sie Haltepunkte von null Drehmoment bis über die Vorspannung im Gewebe (%1 N·mm) auf.</translation>
    </message>
    <message>
        <source>Cannot save: %1</source>
        <translation>Speichern nicht möglich: %1</translation>
    </message>
    <message>
        <source>The reference sensor&apos;s log</source>
        <translation>Das Protokoll des Referenzsensors</translation>
    </message>
    <message>
        <source>Reference log (timeS,torqueNmm) (*.csv);;All files (*)</source>
        <translation>Referenzprotokoll (timeS,torqueNmm) (*.csv);;Alle Dateien (*)</translation>
    </message>
    <message>
        <source>Save the calibrated bench profile</source>
        <translation>Kalibriertes Prüfstandsprofil speichern</translation>
    </message>
    <message>
        <source>Bench profile (*.json)</source>
        <translation>Prüfstandsprofil (*.json)</translation>
    </message>
    <message>
        <source>Saved to %1. Start the console with it (--profile) to use it.</source>
        <translation>Gespeichert unter %1. Starten Sie die Konsole damit (--profile), um es zu verwenden.</translation>
    </message>
    <message>
        <source>Not saved: %1</source>
        <translation>Nicht gespeichert: %1</translation>
    </message>
    <message>
        <source>Calibrate the torque handle</source>
        <translation>Drehmomentgriff kalibrieren</translation>
    </message>
    <message>
        <source>Capture a hold</source>
        <translation>Haltepunkt aufnehmen</translation>
    </message>
    <message>
        <source>Simulated reference sensor</source>
        <translation>Simulierter Referenzsensor</translation>
    </message>
    <message>
        <source>The simulator&apos;s fixture holds the torque below; its reference sensor reads it</source>
        <translation>Die Vorrichtung des Simulators hält das unten angegebene Drehmoment; ihr Referenzsensor misst es</translation>
    </message>
    <message>
        <source>Fixture torque:</source>
        <translation>Drehmoment der Vorrichtung:</translation>
    </message>
    <message>
        <source>Typed value</source>
        <translation>Eingegebener Wert</translation>
    </message>
    <message>
        <source>Reference reads:</source>
        <translation>Referenz zeigt:</translation>
    </message>
    <message>
        <source>Reference file</source>
        <translation>Referenzdatei</translation>
    </message>
    <message>
        <source>a log of timeS,torqueNmm rows: their mean</source>
        <translation>ein Protokoll mit Zeilen timeS,torqueNmm: ihr Mittelwert</translation>
    </message>
    <message>
        <source>&amp;Browse…</source>
        <translation>&amp;Durchsuchen…</translation>
    </message>
    <message>
        <source>&amp;Capture</source>
        <translation>&amp;Aufnehmen</translation>
    </message>
    <message>
        <source>Let the handle settle for 0.3 s, then average its counts over 0.5 s</source>
        <translation>Den Griff 0,3 s zur Ruhe kommen lassen, dann seine Zählwerte über 0,5 s mitteln</translation>
    </message>
    <message>
        <source>Counts</source>
        <translation>Zählwerte</translation>
    </message>
    <message>
        <source>± counts</source>
        <translation>± Zählwerte</translation>
    </message>
    <message>
        <source>Reference (N·mm)</source>
        <translation>Referenz (N·mm)</translation>
    </message>
    <message>
        <source>± N·mm</source>
        <translation>± N·mm</translation>
    </message>
    <message>
        <source>Residual (N·mm)</source>
        <translation>Residuum (N·mm)</translation>
    </message>
    <message>
        <source>Source</source>
        <translation>Quelle</translation>
    </message>
    <message>
        <source>&amp;Delete pair</source>
        <translation>Paar &amp;löschen</translation>
    </message>
    <message>
        <source>Degree:</source>
        <translation>Grad:</translation>
    </message>
    <message>
        <source>Save &amp;as…</source>
        <translation>Speichern &amp;unter…</translation>
    </message>
    <message>
        <source>C&amp;lose</source>
        <translation>Schl&amp;ießen</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <comment>the emergency stop button: large, at most two short lines</comment>
        <translation>NOT-AUS</translation>
    </message>
    <message>
        <source>Stop every pump now (Esc), from any state</source>
        <translation>Alle Pumpen sofort stoppen (Esc), aus jedem Zustand</translation>
    </message>
</context>
<context>
    <name>coil::ui::TrackerWizard</name>
    <message>
        <source>&lt;p&gt;&lt;b&gt;What will move:&lt;/b&gt; the robot goes through %1 poses spread over its workspace, the chambers between %L2 and %L3 kPa (clear of the plate&apos;s swept volume when a plate is tracked), and holds each until the tracker has averaged at least 80 frames of the tip.&lt;/p&gt;&lt;p&gt;The model&apos;s tips are then registered to the tracked tips (with the actuator&apos;s constants fitted alongside, so that the model&apos;s error does not bias the mounting): the new trackerToBase. A registration needs at least %4 usable poses that are not nearly coplanar. Esc or the E-STOP stops everything at once.&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Was sich bewegt:&lt;/b&gt; Der Roboter fährt %1 über seinen Arbeitsraum verteilte Posen an, die Kammern zwischen %L2 und %L3 kPa (mit Abstand zum überstrichenen Volumen der Platte, wenn eine getrackt wird), und hält jede, bis der Tracker mindestens 80 Bilder der Spitze gemittelt hat.&lt;/p&gt;&lt;p&gt;Dann werden die Spitzen des Modells auf die getrackten Spitzen registriert (die Konstanten des Aktors werden mit angepasst, damit der Modellfehler die Montage nicht verfälscht): das neue trackerToBase. Eine Registrierung braucht mindestens %4 brauchbare Posen, die nicht fast in einer Ebene liegen. Esc oder der NOT-HALT stoppt sofort alles.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Tracker registration: %1 poses</source>
        <translation>Tracker-Registrierung: %1 Posen</translation>
    </message>
    <message>
        <source>Exclude</source>
        <translation>Ausschließen</translation>
    </message>
    <message>
        <source>Not registered: %1. Nothing can be saved; include poses again, or run again.</source>
        <translation>Nicht registriert: %1. Es kann nichts gespeichert werden; nehmen Sie Posen wieder auf oder führen Sie den Lauf erneut aus.</translation>
    </message>
    <message>
        <source>%1 of %2 poses registered. FRE %L3 mm, leave-one-out TRE %L4 mm.
The new trackerToBase moves %L5 mm and %L6° from the profile&apos;s (a tip at the poses moves %L7 mm).</source>
        <translation>%1 von %2 Posen registriert. FRE %L3 mm, Leave-one-out-TRE %L4 mm.
Das neue trackerToBase weicht %L5 mm und %L6° von dem des Profils ab (eine Spitze bei den Posen verschiebt sich um %L7 mm).</translation>
    </message>
    <message>
        <source>Calibrate the tracker</source>
        <translation>Tracker kalibrieren</translation>
    </message>
    <message>
        <source>Poses</source>
        <translation>Posen</translation>
    </message>
    <message>
        <source>How many poses to register: at least %1</source>
        <translation>Wie viele Posen registriert werden: mindestens %1</translation>
    </message>
    <message>
        <source>Pose</source>
        <translation>Pose</translation>
    </message>
    <message>
        <source>Pressures (kPa)</source>
        <translation>Drücke (kPa)</translation>
    </message>
    <message>
        <source>Frames</source>
        <translation>Bilder</translation>
    </message>
    <message>
        <source>Residual (mm)</source>
        <translation>Residuum (mm)</translation>
    </message>
    <message>
        <source>Leave-one-out TRE (mm)</source>
        <translation>Leave-one-out-TRE (mm)</translation>
    </message>
</context>
</TS>
