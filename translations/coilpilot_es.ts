<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="es_ES">
<context>
    <name>ReportText</name>
    <message>
        <source>Anchors</source>
        <translation>Anclajes</translation>
    </message>
    <message>
        <source>anchor</source>
        <translation>anclaje</translation>
    </message>
    <message>
        <source>target</source>
        <translation>objetivo</translation>
    </message>
    <message>
        <source>error (mm)</source>
        <translation>error (mm)</translation>
    </message>
    <message>
        <source>tracked error (mm)</source>
        <translation>error medido por el rastreador (mm)</translation>
    </message>
    <message>
        <source>preload (N·mm)</source>
        <translation>precarga (N·mm)</translation>
    </message>
    <message>
        <source>peak (N·mm)</source>
        <translation>pico (N·mm)</translation>
    </message>
    <message>
        <source>max force (N)</source>
        <translation>fuerza máx. (N)</translation>
    </message>
    <message>
        <source>The %1 calibration&apos;s fit refused its holds: %2</source>
        <translation>El ajuste de la calibración %1 rechazó sus posiciones de espera: %2</translation>
    </message>
    <message>
        <source>Actuator calibration</source>
        <translation>Calibración del actuador</translation>
    </message>
    <message>
        <source>chamber</source>
        <translation>cámara</translation>
    </message>
    <message>
        <source>max error above %1 kPa (mm)</source>
        <translation>error máx. por encima de %1 kPa (mm)</translation>
    </message>
    <message>
        <source>RMS above (mm)</source>
        <translation>RMS por encima (mm)</translation>
    </message>
    <message>
        <source>uncertain</source>
        <translation>incierto</translation>
    </message>
    <message>
        <source>Runs</source>
        <translation>Ejecuciones</translation>
    </message>
    <message>
        <source>run</source>
        <translation>ejecución</translation>
    </message>
    <message>
        <source>kind</source>
        <translation>tipo</translation>
    </message>
    <message>
        <source>what</source>
        <translation>qué</translation>
    </message>
    <message>
        <source>from (s)</source>
        <translation>desde (s)</translation>
    </message>
    <message>
        <source>length (s)</source>
        <translation>duración (s)</translation>
    </message>
    <message>
        <source>how it ended</source>
        <translation>cómo terminó</translation>
    </message>
    <message>
        <source>The traces compared</source>
        <translation>Las trayectorias comparadas</translation>
    </message>
    <message>
        <source>goals</source>
        <translation>objetivos</translation>
    </message>
    <message>
        <source>reached</source>
        <translation>alcanzados</translation>
    </message>
    <message>
        <source>skipped</source>
        <translation>omitidos</translation>
    </message>
    <message>
        <source>median (mm)</source>
        <translation>mediana (mm)</translation>
    </message>
    <message>
        <source>p95 (mm)</source>
        <translation>p95 (mm)</translation>
    </message>
    <message>
        <source>max (mm)</source>
        <translation>máx. (mm)</translation>
    </message>
    <message>
        <source>The go-to-targets compared</source>
        <translation>Las idas al objetivo comparadas</translation>
    </message>
    <message>
        <source>final error (mm)</source>
        <translation>error final (mm)</translation>
    </message>
    <message>
        <source>The anchor procedures compared</source>
        <translation>Los procedimientos de anclaje comparados</translation>
    </message>
    <message>
        <source>anchors</source>
        <translation>anclajes</translation>
    </message>
    <message>
        <source>mean error (mm)</source>
        <translation>error medio (mm)</translation>
    </message>
    <message>
        <source>max error (mm)</source>
        <translation>error máx. (mm)</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>desconocido</translation>
    </message>
    <message>
        <source>%1 session: %2</source>
        <translation>Sesión %1: %2</translation>
    </message>
    <message>
        <source>Run %1: %2 — %3 to %4 s (%5 s), %6</source>
        <translation>Ejecución %1: %2 — de %3 a %4 s (%5 s), %6</translation>
    </message>
    <message>
        <source>%1 of %2 goals reached, %3 skipped; error median %4 mm, p95 %5 mm, max %6 mm (%7)</source>
        <translation>%1 de %2 objetivos alcanzados, %3 omitidos; error mediana %4 mm, p95 %5 mm, máx. %6 mm (%7)</translation>
    </message>
    <message>
        <source>no goal reached</source>
        <translation>ningún objetivo alcanzado</translation>
    </message>
    <message>
        <source>target %1; the tip %2 mm from it at the end</source>
        <translation>objetivo %1; la punta a %2 mm de él al final</translation>
    </message>
    <message>
        <source>%1 anchors; mean error %2 mm; max contact force %3 N</source>
        <translation>%1 anclajes; error medio %2 mm; fuerza de contacto máx. %3 N</translation>
    </message>
    <message>
        <source>no holds recorded</source>
        <translation>ninguna posición de espera registrada</translation>
    </message>
    <message>
        <source>CoilPilot report</source>
        <translation>Informe de CoilPilot</translation>
    </message>
    <message>
        <source>CoilPilot experiment report</source>
        <translation>Informe de experimento de CoilPilot</translation>
    </message>
    <message>
        <source>1 session, reported by CoilPilot %1.</source>
        <translation>1 sesión, informada por CoilPilot %1.</translation>
    </message>
    <message>
        <source>%1 sessions, reported by CoilPilot %2.</source>
        <translation>%1 sesiones, informadas por CoilPilot %2.</translation>
    </message>
    <message>
        <source>Figure %1. %2</source>
        <translation>Figura %1. %2</translation>
    </message>
    <message>
        <source>Comparison</source>
        <translation>Comparación</translation>
    </message>
    <message>
        <source>session</source>
        <translation>sesión</translation>
    </message>
    <message>
        <source>command</source>
        <translation>orden</translation>
    </message>
    <message>
        <source>seed</source>
        <translation>semilla</translation>
    </message>
    <message>
        <source>duration (s)</source>
        <translation>duración (s)</translation>
    </message>
    <message>
        <source>goals reached</source>
        <translation>objetivos alcanzados</translation>
    </message>
    <message>
        <source>median error (mm)</source>
        <translation>error mediano (mm)</translation>
    </message>
    <message>
        <source>mean anchor error (mm)</source>
        <translation>error medio de anclaje (mm)</translation>
    </message>
    <message>
        <source>safety events</source>
        <translation>eventos de seguridad</translation>
    </message>
    <message>
        <source>%1 of %2</source>
        <translation>%1 de %2</translation>
    </message>
    <message>
        <source>built in: %1</source>
        <translation>integrado: %1</translation>
    </message>
    <message>
        <source>bench profile</source>
        <translation>perfil del banco</translation>
    </message>
    <message>
        <source>started (UTC)</source>
        <translation>inicio (UTC)</translation>
    </message>
    <message>
        <source>recorded by</source>
        <translation>registrado por</translation>
    </message>
    <message>
        <source>CoilPilot %1 (%2 clock)</source>
        <translation>CoilPilot %1 (reloj %2)</translation>
    </message>
    <message>
        <source>session file</source>
        <translation>archivo de sesión</translation>
    </message>
    <message>
        <source>duration</source>
        <translation>duración</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
    <message>
        <source>runs</source>
        <translation>ejecuciones</translation>
    </message>
    <message>
        <source>none</source>
        <translation>ninguna</translation>
    </message>
    <message>
        <source>Safety events</source>
        <translation>Eventos de seguridad</translation>
    </message>
    <message>
        <source>time (s)</source>
        <translation>tiempo (s)</translation>
    </message>
    <message>
        <source>cause</source>
        <translation>causa</translation>
    </message>
    <message>
        <source>message</source>
        <translation>mensaje</translation>
    </message>
    <message>
        <source>IDLE</source>
        <translation>INACTIVO</translation>
    </message>
    <message>
        <source>AUTO</source>
        <translation>AUTO</translation>
    </message>
    <message>
        <source>MANUAL</source>
        <translation>MANUAL</translation>
    </message>
    <message>
        <source>HOLD</source>
        <translation>RETENCIÓN</translation>
    </message>
    <message>
        <source>SAFE HOLD</source>
        <translation>RETENCIÓN SEGURA</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <translation>PARADA DE EMERGENCIA</translation>
    </message>
    <message>
        <source>The path and the tip in the robot&apos;s base frame {B}</source>
        <translation>La trayectoria y la punta en el sistema base {B} del robot</translation>
    </message>
    <message>
        <source>The traced path (grey), the true tip (blue, the simulator&apos;s ground truth) and the tracked tip (orange), seen from above (x–y) and from the side (x–z).</source>
        <translation>La trayectoria recorrida (gris), la punta real (azul, la referencia del simulador) y la punta medida por el rastreador (naranja), vistas desde arriba (x–y) y de lado (x–z).</translation>
    </message>
    <message>
        <source>top view</source>
        <translation>vista superior</translation>
    </message>
    <message>
        <source>side view</source>
        <translation>vista lateral</translation>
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
        <translation>punta rastreada</translation>
    </message>
    <message>
        <source>path</source>
        <translation>trayectoria</translation>
    </message>
    <message>
        <source>true tip</source>
        <translation>punta real</translation>
    </message>
    <message>
        <source>The tip&apos;s error at each goal along the path</source>
        <translation>El error de la punta en cada objetivo a lo largo de la trayectoria</translation>
    </message>
    <message>
        <source>The distance of the tip from each goal when it was reached; goals reached in contact with the plate are marked. A gap is a goal skipped.</source>
        <translation>La distancia de la punta a cada objetivo al alcanzarlo; se marcan los objetivos alcanzados en contacto con la placa. Un hueco es un objetivo omitido.</translation>
    </message>
    <message>
        <source>goal</source>
        <translation>objetivo</translation>
    </message>
    <message>
        <source>error</source>
        <translation>error</translation>
    </message>
    <message>
        <source>in contact</source>
        <translation>en contacto</translation>
    </message>
    <message>
        <source>median %1 mm</source>
        <translation>mediana %1 mm</translation>
    </message>
    <message>
        <source>p95 %1 mm</source>
        <translation>p95 %1 mm</translation>
    </message>
    <message>
        <source>The distribution of the tip&apos;s error over the goals reached</source>
        <translation>La distribución del error de la punta sobre los objetivos alcanzados</translation>
    </message>
    <message>
        <source>The share of goals reached within each error, with the median, the 95th percentile and the maximum marked.</source>
        <translation>La proporción de objetivos alcanzados dentro de cada error, con la mediana, el percentil 95 y el máximo marcados.</translation>
    </message>
    <message>
        <source>goals within (%)</source>
        <translation>objetivos dentro (%)</translation>
    </message>
    <message>
        <source>median %1</source>
        <translation>mediana %1</translation>
    </message>
    <message>
        <source>max %1</source>
        <translation>máx. %1</translation>
    </message>
    <message>
        <source>The session&apos;s timeline</source>
        <translation>La cronología de la sesión</translation>
    </message>
    <message>
        <source>The runs (numbered as in the list of runs), the loop&apos;s mode (Idle, Auto: the closed loop, Manual: the keyboard, Hold, SafeHold, E-stop), the safety events and warnings, and each chamber&apos;s set point (dashed) and measured pressure (solid), on one time axis over the session.</source>
        <translation>Las ejecuciones (numeradas como en la lista de ejecuciones), el modo del lazo (Inactivo, Auto: el lazo cerrado, Manual: el teclado, Retención, Retención segura, Parada de emergencia), los eventos de seguridad y los avisos, y la consigna (discontinua) y la presión medida (continua) de cada cámara, en un solo eje de tiempo sobre la sesión.</translation>
    </message>
    <message>
        <source>mode</source>
        <translation>modo</translation>
    </message>
    <message>
        <source>events</source>
        <translation>eventos</translation>
    </message>
    <message>
        <source>safety event</source>
        <translation>evento de seguridad</translation>
    </message>
    <message>
        <source>warning</source>
        <translation>aviso</translation>
    </message>
    <message>
        <source>pressure (kPa)</source>
        <translation>presión (kPa)</translation>
    </message>
    <message>
        <source>set %1</source>
        <translation>consigna %1</translation>
    </message>
    <message>
        <source>chamber %1</source>
        <translation>cámara %1</translation>
    </message>
    <message>
        <source>Anchors against their targets on the plate</source>
        <translation>Anclajes frente a sus objetivos en la placa</translation>
    </message>
    <message>
        <source>Left: each anchor (blue) where it went in and its target (black), in the plate&apos;s frame {S}, as the tracker placed it. Right: each anchor&apos;s offset from its target (tracked), with circles at the mean and the largest error (the ground truth where the bench is simulated).</source>
        <translation>Izquierda: cada anclaje (azul) donde entró y su objetivo (negro), en el sistema {S} de la placa, tal como lo situó el rastreador. Derecha: el desplazamiento de cada anclaje respecto a su objetivo (rastreado), con círculos en el error medio y en el mayor (la referencia donde el banco es simulado).</translation>
    </message>
    <message>
        <source>on the plate</source>
        <translation>en la placa</translation>
    </message>
    <message>
        <source>x on the plate (mm)</source>
        <translation>x en la placa (mm)</translation>
    </message>
    <message>
        <source>y on the plate (mm)</source>
        <translation>y en la placa (mm)</translation>
    </message>
    <message>
        <source>offset from the target</source>
        <translation>desplazamiento respecto al objetivo</translation>
    </message>
    <message>
        <source>x offset (mm)</source>
        <translation>desplazamiento x (mm)</translation>
    </message>
    <message>
        <source>y offset (mm)</source>
        <translation>desplazamiento y (mm)</translation>
    </message>
    <message>
        <source>mean %1 mm</source>
        <translation>media %1 mm</translation>
    </message>
    <message>
        <source>max %1 mm</source>
        <translation>máx. %1 mm</translation>
    </message>
    <message>
        <source>Each anchor&apos;s implant error</source>
        <translation>El error de implantación de cada anclaje</translation>
    </message>
    <message>
        <source>The error of each anchor (bars: from the ground truth where the bench is simulated, else the tracker) and the tracked error (points), with the mean.</source>
        <translation>El error de cada anclaje (barras: de la referencia donde el banco es simulado, si no del rastreador) y el error rastreado (puntos), con la media.</translation>
    </message>
    <message>
        <source>tracked</source>
        <translation>rastreado</translation>
    </message>
    <message>
        <source>The handle&apos;s torque for each anchor</source>
        <translation>El par del mango para cada anclaje</translation>
    </message>
    <message>
        <source>From the anchor&apos;s loading to its check: the preload (dashed, and when it was reached), the deployment peak the procedure measured (dashed) and the detected self-release (vertical line).</source>
        <translation>Desde la carga del anclaje hasta su comprobación: la precarga (discontinua, y cuándo se alcanzó), el pico de despliegue que midió el procedimiento (discontinuo) y la liberación automática detectada (línea vertical).</translation>
    </message>
    <message>
        <source>anchor %1</source>
        <translation>anclaje %1</translation>
    </message>
    <message>
        <source>time since loading (s)</source>
        <translation>tiempo desde la carga (s)</translation>
    </message>
    <message>
        <source>torque (N·mm)</source>
        <translation>par (N·mm)</translation>
    </message>
    <message>
        <source>torque</source>
        <translation>par</translation>
    </message>
    <message>
        <source>preload %1</source>
        <translation>precarga %1</translation>
    </message>
    <message>
        <source>preload reached</source>
        <translation>precarga alcanzada</translation>
    </message>
    <message>
        <source>release</source>
        <translation>liberación</translation>
    </message>
    <message>
        <source>peak %1</source>
        <translation>pico %1</translation>
    </message>
    <message>
        <source>Contact force over time</source>
        <translation>Fuerza de contacto en el tiempo</translation>
    </message>
    <message>
        <source>The force on the plate: the true force where the bench is simulated and the force the loop sensed through the SBA&apos;s compliance, with the 5.5 N line above which tissue is damaged.</source>
        <translation>La fuerza sobre la placa: la fuerza real donde el banco es simulado y la fuerza que el lazo percibió a través de la flexibilidad del SBA, con la línea de 5,5 N por encima de la cual se daña el tejido.</translation>
    </message>
    <message>
        <source>force (N)</source>
        <translation>fuerza (N)</translation>
    </message>
    <message>
        <source>true force</source>
        <translation>fuerza real</translation>
    </message>
    <message>
        <source>sensed force</source>
        <translation>fuerza percibida</translation>
    </message>
    <message>
        <source>tissue damage 5.5 N</source>
        <translation>daño tisular 5,5 N</translation>
    </message>
    <message>
        <source>Displacement against pressure per chamber: %1 holds, the model before and after the fit</source>
        <translation>Desplazamiento frente a presión por cámara: %1 posiciones de espera, el modelo antes y después del ajuste</translation>
    </message>
    <message>
        <source>Chamber %1</source>
        <translation>Cámara %1</translation>
    </message>
    <message>
        <source>tip displacement (mm)</source>
        <translation>desplazamiento de la punta (mm)</translation>
    </message>
    <message>
        <source>measured, rising</source>
        <translation>medido, subiendo</translation>
    </message>
    <message>
        <source>measured, falling</source>
        <translation>medido, bajando</translation>
    </message>
    <message>
        <source>model before</source>
        <translation>modelo antes</translation>
    </message>
    <message>
        <source>model after</source>
        <translation>modelo después</translation>
    </message>
    <message>
        <source>stiction</source>
        <translation>adherencia</translation>
    </message>
    <message>
        <source>stiction band</source>
        <translation>banda de adherencia</translation>
    </message>
    <message>
        <source>The paper&apos;s Fig. 3c: per chamber, the measured displacement against its pressure (up and down: the hysteresis) with the model before and after the fit; below %1 kPa (shaded) the films&apos; stiction.</source>
        <translation>La Fig. 3c del artículo: por cámara, el desplazamiento medido frente a su presión (subiendo y bajando: la histéresis) con el modelo antes y después del ajuste; por debajo de %1 kPa (sombreado), la adherencia de las láminas.</translation>
    </message>
    <message>
        <source>The fit&apos;s residual at each hold</source>
        <translation>El residuo del ajuste en cada posición de espera</translation>
    </message>
    <message>
        <source>The distance between the fitted model&apos;s tip and the tracked tip at each hold, against the hold&apos;s highest pressure; holds in the stiction band are not fitted.</source>
        <translation>La distancia entre la punta del modelo ajustado y la punta rastreada en cada posición de espera, frente a la presión más alta de esa posición; las posiciones en la banda de adherencia no se ajustan.</translation>
    </message>
    <message>
        <source>highest chamber pressure (kPa)</source>
        <translation>presión de cámara más alta (kPa)</translation>
    </message>
    <message>
        <source>residual (mm)</source>
        <translation>residuo (mm)</translation>
    </message>
    <message>
        <source>fitted</source>
        <translation>ajustado</translation>
    </message>
    <message>
        <source>not fitted</source>
        <translation>no ajustado</translation>
    </message>
    <message>
        <source>RMS %1 mm</source>
        <translation>RMS %1 mm</translation>
    </message>
    <message>
        <source>Tracker registration: each pose&apos;s residual and leave-one-out error</source>
        <translation>Registro del rastreador: residuo y error dejando una fuera de cada pose</translation>
    </message>
    <message>
        <source>Per pose, the registered model tip&apos;s distance from the tracked tip (bars) and the target registration error with that pose left out (points); FRE and TRE are their RMS.</source>
        <translation>Por pose, la distancia de la punta del modelo registrado a la punta rastreada (barras) y el error de registro del objetivo sin esa pose (puntos); FRE y TRE son sus RMS.</translation>
    </message>
    <message>
        <source>pose</source>
        <translation>pose</translation>
    </message>
    <message>
        <source>distance (mm)</source>
        <translation>distancia (mm)</translation>
    </message>
    <message>
        <source>residual</source>
        <translation>residuo</translation>
    </message>
    <message>
        <source>leave-one-out TRE</source>
        <translation>TRE dejando una fuera</translation>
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
        <translation>Medición por foto %1: %2</translation>
    </message>
    <message>
        <source>the photo, matches drawn</source>
        <translation>la foto, con las correspondencias dibujadas</translation>
    </message>
    <message>
        <source>anchors against targets</source>
        <translation>anclajes frente a objetivos</translation>
    </message>
    <message>
        <source>The photo with each anchor (circle, numbered) joined to its target, and the same in millimetres on the plate.</source>
        <translation>La foto con cada anclaje (círculo, numerado) unido a su objetivo, y lo mismo en milímetros sobre la placa.</translation>
    </message>
    <message>
        <source>The photo %1 is no longer there; the anchors and targets in millimetres as measured.</source>
        <translation>La foto %1 ya no está; los anclajes y objetivos en milímetros, tal como se midieron.</translation>
    </message>
    <message>
        <source>within (%)</source>
        <translation>dentro (%)</translation>
    </message>
    <message>
        <source>%1. seed %2</source>
        <translation>%1. semilla %2</translation>
    </message>
    <message>
        <source>%1, one line per session.</source>
        <translation>%1, una línea por sesión.</translation>
    </message>
    <message>
        <source>The trace error&apos;s distribution per session</source>
        <translation>La distribución del error de trayectoria por sesión</translation>
    </message>
    <message>
        <source>The anchors&apos; error&apos;s distribution per session</source>
        <translation>La distribución del error de los anclajes por sesión</translation>
    </message>
    <message>
        <source>anchor error (mm)</source>
        <translation>error de anclaje (mm)</translation>
    </message>
    <message>
        <source>ground truth</source>
        <translation>referencia</translation>
    </message>
    <message>
        <source>tracker</source>
        <translation>rastreador</translation>
    </message>
    <message>
        <source>another run began</source>
        <translation>empezó otra ejecución</translation>
    </message>
    <message>
        <source>trace</source>
        <translation>trayectoria</translation>
    </message>
    <message>
        <source>measured</source>
        <translation>medido</translation>
    </message>
    <message>
        <source>the anchor procedure began</source>
        <translation>empezó el procedimiento de anclaje</translation>
    </message>
    <message>
        <source>anchor procedure</source>
        <translation>procedimiento de anclaje</translation>
    </message>
    <message>
        <source>every anchor implanted</source>
        <translation>todos los anclajes implantados</translation>
    </message>
    <message>
        <source>SAFE HOLD (the procedure aborted)</source>
        <translation>RETENCIÓN SEGURA (procedimiento abortado)</translation>
    </message>
    <message>
        <source>the procedure left its anchors</source>
        <translation>el procedimiento dejó sus anclajes</translation>
    </message>
    <message>
        <source>E-stop</source>
        <translation>parada de emergencia</translation>
    </message>
    <message>
        <source>manual control</source>
        <translation>control manual</translation>
    </message>
    <message>
        <source>the path done</source>
        <translation>trayectoria completada</translation>
    </message>
    <message>
        <source>reset</source>
        <translation>restablecido</translation>
    </message>
    <message>
        <source>stopped</source>
        <translation>detenido</translation>
    </message>
    <message>
        <source>the session ended</source>
        <translation>la sesión terminó</translation>
    </message>
    <message>
        <source>go-to-target</source>
        <translation>ir al objetivo</translation>
    </message>
    <message>
        <source>implant</source>
        <translation>implantación</translation>
    </message>
    <message>
        <source>calibration</source>
        <translation>calibración</translation>
    </message>
    <message>
        <source>torque-capture</source>
        <translation>captura de par</translation>
    </message>
    <message>
        <source>measurement</source>
        <translation>medición</translation>
    </message>
    <message>
        <source>virtual</source>
        <translation>virtual</translation>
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
        <translation>Importación</translation>
    </message>
    <message>
        <source>Save registration to bench profile</source>
        <translation>Guardar el registro en el perfil del banco</translation>
    </message>
    <message>
        <source>Bench profile (*.json)</source>
        <translation>Perfil del banco (*.json)</translation>
    </message>
    <message>
        <source>no device set for this role</source>
        <translation>no hay ningún dispositivo para esta función</translation>
    </message>
    <message>
        <source>no device was made</source>
        <translation>no se creó ningún dispositivo</translation>
    </message>
    <message>
        <source>Quit</source>
        <translation>Salir</translation>
    </message>
    <message>
        <source>The bench is live (%1). Quitting stops the robot and vents every chamber first; the E-STOP stays live until the window closes.</source>
        <translation>El banco está activo (%1). Al salir, primero se detiene el robot y se vacía cada cámara; la PARADA DE EMERGENCIA sigue activa hasta que se cierre la ventana.</translation>
    </message>
    <message>
        <source>Stop, vent and quit</source>
        <translation>Detener, vaciar y salir</translation>
    </message>
    <message>
        <source>Quitting: stopping the robot and venting every chamber before the window closes. Esc or the E-STOP stops the pumps at once.</source>
        <translation>Saliendo: se detiene el robot y se vacía cada cámara antes de cerrar la ventana. Esc o la PARADA DE EMERGENCIA detiene las bombas al instante.</translation>
    </message>
    <message>
        <source>the bench is stopping</source>
        <translation>el banco se está deteniendo</translation>
    </message>
</context>
<context>
    <name>coil::ui::ActuatorPlotView</name>
    <message>
        <source>Displacement against pressure per chamber: %1 holds, the model before and after the fit</source>
        <translation>Desplazamiento frente a presión por cámara: %1 posiciones de espera, el modelo antes y después del ajuste</translation>
    </message>
    <message>
        <source>Chamber %1</source>
        <translation>Cámara %1</translation>
    </message>
    <message>
        <source>pressure (kPa)</source>
        <translation>presión (kPa)</translation>
    </message>
    <message>
        <source>tip displacement (mm)</source>
        <translation>desplazamiento de la punta (mm)</translation>
    </message>
    <message>
        <source>measured, rising</source>
        <translation>medido, subiendo</translation>
    </message>
    <message>
        <source>measured, falling</source>
        <translation>medido, bajando</translation>
    </message>
    <message>
        <source>model before</source>
        <translation>modelo antes</translation>
    </message>
    <message>
        <source>model after</source>
        <translation>modelo después</translation>
    </message>
    <message>
        <source>stiction</source>
        <translation>adherencia</translation>
    </message>
    <message>
        <source>stiction band</source>
        <translation>banda de adherencia</translation>
    </message>
</context>
<context>
    <name>coil::ui::ActuatorWizard</name>
    <message>
        <source>&lt;p&gt;&lt;b&gt;What will move:&lt;/b&gt; all three chambers inflate together from deflated up to %L1 kPa and back down, then each chamber alone and then each pair from %L2 kPa up to %L1 kPa and back, the others held at %L2 kPa: %3 holds, each waited out and averaged over the tracked tip. The robot bends as far as the sweep takes it: keep the workspace clear.&lt;/p&gt;&lt;p&gt;With a plate tracked, the sweep stops short of its swept volume. The sweep never goes above the ceiling, %L4 kPa. Esc or the E-STOP stops everything at once.&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Qué se moverá:&lt;/b&gt; las tres cámaras se inflan juntas desde desinfladas hasta %L1 kPa y vuelven a bajar; después cada cámara sola y luego cada par desde %L2 kPa hasta %L1 kPa y de vuelta, con las demás a %L2 kPa: %3 posiciones de espera, cada una estabilizada y promediada sobre la punta rastreada. El robot se curva tanto como lo lleve el barrido: mantenga libre el espacio de trabajo.&lt;/p&gt;&lt;p&gt;Si se rastrea una placa, el barrido se detiene antes de su volumen barrido. El barrido nunca supera el límite de %L4 kPa. Esc o la PARADA DE EMERGENCIA lo detienen todo al instante.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Actuator sweep to %L1 kPa: all chambers together, then each alone and in pairs</source>
        <translation>Barrido del actuador hasta %L1 kPa: todas las cámaras juntas y después cada una sola y por pares</translation>
    </message>
    <message>
        <source>Calibrate the actuator</source>
        <translation>Calibrar el actuador</translation>
    </message>
    <message>
        <source>Sweep up to</source>
        <translation>Barrer hasta</translation>
    </message>
    <message>
        <source> kPa</source>
        <translation> kPa</translation>
    </message>
    <message>
        <source>The sweep&apos;s top: from %L1 kPa (enough of the curve above the stiction band) up to the ceiling, %L2 kPa</source>
        <translation>El máximo del barrido: desde %L1 kPa (suficiente curva por encima de la banda de adherencia) hasta el límite de %L2 kPa</translation>
    </message>
    <message>
        <source>Chamber</source>
        <translation>Cámara</translation>
    </message>
    <message>
        <source>Model</source>
        <translation>Modelo</translation>
    </message>
    <message>
        <source>above %L1 kPa</source>
        <translation>por encima de %L1 kPa</translation>
    </message>
    <message>
        <source>below %L1 kPa</source>
        <translation>por debajo de %L1 kPa</translation>
    </message>
    <message>
        <source>%1
max (mm)</source>
        <translation>%1
máx. (mm)</translation>
    </message>
    <message>
        <source>%1
max (%)</source>
        <translation>%1
máx. (%)</translation>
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
        <translation>Cámara %1</translation>
    </message>
    <message>
        <source>before the fit</source>
        <translation>antes del ajuste</translation>
    </message>
    <message>
        <source>after the fit</source>
        <translation>después del ajuste</translation>
    </message>
    <message>
        <source>The fit failed: %1. Nothing can be saved.</source>
        <translation>El ajuste ha fallado: %1. No se puede guardar nada.</translation>
    </message>
    <message>
        <source>%1 holds in %L2 s of bench time; the chambers vented.</source>
        <translation>%1 posiciones de espera en %L2 s de tiempo de banco; las cámaras se han vaciado.</translation>
    </message>
    <message>
        <source>Open-end correction c per chamber: %1 → %2</source>
        <translation>Corrección de extremo abierto c por cámara: %1 → %2</translation>
    </message>
    <message>
        <source>Deflated length ℓ0 per chamber: %1 → %2 mm</source>
        <translation>Longitud desinflada ℓ0 por cámara: %1 → %2 mm</translation>
    </message>
    <message>
        <source>Chamber offset d: %L1 → %L2 mm</source>
        <translation>Desplazamiento de cámara d: %L1 → %L2 mm</translation>
    </message>
    <message>
        <source>The tracker&apos;s mounting looks %L1 mm and %L2° off the profile&apos;s trackerToBase: calibrate the tracker too.</source>
        <translation>El montaje del rastreador parece desviarse %L1 mm y %L2° del trackerToBase del perfil: calibre también el rastreador.</translation>
    </message>
    <message>
        <source>Not offered for saving: %1.</source>
        <translation>No se ofrece para guardar: %1.</translation>
    </message>
    <message>
        <source>Stiction band per chamber: below %1 → %2 kPa, exponent %3, play in it %4 mm</source>
        <translation>Banda de adherencia por cámara: por debajo de %1 → %2 kPa, exponente %3, holgura en ella %4 mm</translation>
    </message>
</context>
<context>
    <name>coil::ui::CalibrationWizard</name>
    <message>
        <source>Starting…</source>
        <translation>Iniciando…</translation>
    </message>
    <message>
        <source>Watching the plate before the first hold (%L1 s)…</source>
        <translation>Observando la placa antes de la primera posición (%L1 s)…</translation>
    </message>
    <message>
        <source>Hold %1 of %2 · %L3 s of bench time</source>
        <translation>Posición %1 de %2 · %L3 s de tiempo de banco</translation>
    </message>
    <message>
        <source>All %1 holds taken in %L2 s of bench time.</source>
        <translation>Las %1 posiciones tomadas en %L2 s de tiempo de banco.</translation>
    </message>
    <message>
        <source>Stopped by the E-stop: %1. Nothing was written.</source>
        <translation>Detenido por la parada de emergencia: %1. No se ha escrito nada.</translation>
    </message>
    <message>
        <source>The run failed: %1. Nothing was written.</source>
        <translation>La ejecución ha fallado: %1. No se ha escrito nada.</translation>
    </message>
    <message>
        <source>Cancelled (%1): the chambers hold their pressures. Nothing was written.</source>
        <translation>Cancelado (%1): las cámaras mantienen su presión. No se ha escrito nada.</translation>
    </message>
    <message>
        <source>No plate is tracked: the clearance from the tissue was not checked.</source>
        <translation>No se rastrea ninguna placa: no se ha comprobado la distancia al tejido.</translation>
    </message>
    <message>
        <source>Not saved yet: Save as… writes a new bench profile (never the one the console was started with).</source>
        <translation>Aún sin guardar: Guardar como… escribe un perfil de banco nuevo (nunca aquel con el que se inició la consola).</translation>
    </message>
    <message>
        <source>Save the calibrated bench profile</source>
        <translation>Guardar el perfil de banco calibrado</translation>
    </message>
    <message>
        <source>Bench profile (*.json)</source>
        <translation>Perfil de banco (*.json)</translation>
    </message>
    <message>
        <source>Saved to %1. Start the console with it (--profile) to use it.</source>
        <translation>Guardado en %1. Inicie la consola con él (--profile) para usarlo.</translation>
    </message>
    <message>
        <source>Not saved: %1</source>
        <translation>No guardado: %1</translation>
    </message>
    <message>
        <source>&amp;Start</source>
        <translation>&amp;Iniciar</translation>
    </message>
    <message>
        <source>&amp;Cancel run</source>
        <translation>&amp;Cancelar la ejecución</translation>
    </message>
    <message>
        <source>End the run where it is: the chambers hold their pressures</source>
        <translation>Terminar la ejecución donde está: las cámaras mantienen su presión</translation>
    </message>
    <message>
        <source>&amp;Run again</source>
        <translation>&amp;Repetir</translation>
    </message>
    <message>
        <source>Save &amp;as…</source>
        <translation>Guardar &amp;como…</translation>
    </message>
    <message>
        <source>C&amp;lose</source>
        <translation>C&amp;errar</translation>
    </message>
    <message>
        <source>Start is not possible now: %1.</source>
        <translation>No se puede iniciar ahora: %1.</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <comment>the emergency stop button: large, at most two short lines</comment>
        <translation>PARADA DE EMERGENCIA</translation>
    </message>
    <message>
        <source>Stop every pump now (Esc), from any state</source>
        <translation>Detener todas las bombas ya (Esc), desde cualquier estado</translation>
    </message>
</context>
<context>
    <name>coil::ui::DeviceSetupDialog</name>
    <message>
        <source>Pump controller</source>
        <translation>Controlador de bombas</translation>
    </message>
    <message>
        <source>Tracker</source>
        <translation>Sistema de seguimiento</translation>
    </message>
    <message>
        <source>Torque handle</source>
        <translation>Mango de par</translation>
    </message>
    <message>
        <source>Motile plate</source>
        <translation>Placa móvil</translation>
    </message>
    <message>
        <source>Testing…</source>
        <translation>Probando…</translation>
    </message>
    <message>
        <source>Save bench profile</source>
        <translation>Guardar el perfil del banco</translation>
    </message>
    <message>
        <source>Bench profile (*.json)</source>
        <translation>Perfil del banco (*.json)</translation>
    </message>
    <message>
        <source>Set up devices</source>
        <translation>Configurar dispositivos</translation>
    </message>
    <message>
        <source>Test</source>
        <translation>Probar</translation>
    </message>
    <message>
        <source>Connect this device alone and stream it for a second</source>
        <translation>Conectar solo este dispositivo y recibir datos durante un segundo</translation>
    </message>
    <message>
        <source>settings, as JSON: {&quot;port&quot;: &quot;/dev/ttyACM0&quot;}</source>
        <translation>ajustes, en JSON: {&quot;port&quot;: &quot;/dev/ttyACM0&quot;}</translation>
    </message>
    <message>
        <source>The console keeps the bench it started with. A saved profile is used from the next start (coilpilot --profile FILE); run coilpilot probe FILE to check the whole bench first.</source>
        <translation>La consola mantiene el banco con el que se inició. Un perfil guardado se usa a partir del próximo inicio (coilpilot --profile ARCHIVO); compruebe antes todo el banco con coilpilot probe ARCHIVO.</translation>
    </message>
    <message>
        <source>Save as…</source>
        <translation>Guardar como…</translation>
    </message>
    <message>
        <source>Close</source>
        <translation>Cerrar</translation>
    </message>
    <message>
        <source>%1: cannot write: %2</source>
        <translation>%1: no se puede escribir: %2</translation>
    </message>
    <message>
        <source>Saved to %1. Start the console with it to use these devices.</source>
        <translation>Guardado en %1. Inicie la consola con él para usar estos dispositivos.</translation>
    </message>
</context>
<context>
    <name>coil::ui::GlProbe</name>
    <message>
        <source>no OpenGL context can be created on the &quot;%1&quot; display platform</source>
        <translation>no se puede crear un contexto OpenGL en la plataforma de pantalla «%1»</translation>
    </message>
    <message>
        <source>an OpenGL context was created on &quot;%1&quot; but cannot be made current</source>
        <translation>se creó un contexto OpenGL en «%1», pero no se puede activar</translation>
    </message>
</context>
<context>
    <name>coil::ui::GuideViewer</name>
    <message>
        <source>CoilPilot — User guide</source>
        <translation>CoilPilot — Guía de usuario</translation>
    </message>
    <message>
        <source>Search the guide</source>
        <translation>Buscar en la guía</translation>
    </message>
    <message>
        <source>%1 is not a page of the guide (it is in the source tree)</source>
        <translation>%1 no es una página de la guía (está en el árbol de fuentes)</translation>
    </message>
    <message>
        <source>Pages: %1</source>
        <translation>Páginas: %1</translation>
    </message>
    <message>
        <source>Pages with &quot;%1&quot;: %2 (Enter finds the next)</source>
        <translation>Páginas con «%1»: %2 (Intro busca la siguiente)</translation>
    </message>
</context>
<context>
    <name>coil::ui::LandmarkImportDialog</name>
    <message>
        <source>not stated in the file; %1 assumed</source>
        <translation>no indicado en el archivo; se supone %1</translation>
    </message>
    <message>
        <source>LPS, as stated in the file</source>
        <translation>LPS, según indica el archivo</translation>
    </message>
    <message>
        <source>%1, as stated in the file; converted to LPS</source>
        <translation>%1, según indica el archivo; convertido a LPS</translation>
    </message>
    <message>
        <source>CT fiducials: %1, base fiducials: %2, and their labels do not pair them</source>
        <translation>Fiduciales de TC: %1, fiduciales de la base: %2, y sus etiquetas no los emparejan</translation>
    </message>
    <message>
        <source>Import landmarks</source>
        <translation>Importar puntos de referencia</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt;&lt;br&gt;%2%3 · points: %L4&lt;br&gt;Coordinate system: %5</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;&lt;br&gt;%2%3 · puntos: %L4&lt;br&gt;Sistema de coordenadas: %5</translation>
    </message>
    <message>
        <source>Label</source>
        <translation>Etiqueta</translation>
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
        <translation>Registro TC → base</translation>
    </message>
    <message>
        <source>The bench profile&apos;s: %1</source>
        <translation>La del perfil del banco: %1</translation>
    </message>
    <message>
        <source>From paired fiducials (CT and base frame):</source>
        <translation>A partir de fiduciales emparejados (TC y sistema de la base):</translation>
    </message>
    <message>
        <source>none</source>
        <translation>ninguno</translation>
    </message>
    <message>
        <source>Fiducials</source>
        <translation>Fiduciales</translation>
    </message>
    <message>
        <source>Landmarks (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt)</source>
        <translation>Puntos de referencia (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt)</translation>
    </message>
    <message>
        <source>CT fiducials…</source>
        <translation>Fiduciales de TC…</translation>
    </message>
    <message>
        <source>Base fiducials…</source>
        <translation>Fiduciales de la base…</translation>
    </message>
    <message>
        <source>Fit a uniform scale too (similarity)</source>
        <translation>Ajustar también una escala uniforme (semejanza)</translation>
    </message>
    <message>
        <source>Use</source>
        <translation>Usar</translation>
    </message>
    <message>
        <source>Fiducial</source>
        <translation>Fiducial</translation>
    </message>
    <message>
        <source>Residual (mm)</source>
        <translation>Residuo (mm)</translation>
    </message>
    <message>
        <source>Save to bench profile…</source>
        <translation>Guardar en el perfil del banco…</translation>
    </message>
    <message>
        <source>Use as the path</source>
        <translation>Usar como trayectoria</translation>
    </message>
    <message>
        <source>identity (the landmarks are in the base frame)</source>
        <translation>identidad (los puntos de referencia están en el sistema de la base)</translation>
    </message>
    <message>
        <source>rotation %L1°, translation (%2, %3, %4) mm%5</source>
        <translation>rotación %L1°, traslación (%2; %3; %4) mm%5</translation>
    </message>
    <message>
        <source>, scale %L1</source>
        <translation>, escala %L1</translation>
    </message>
    <message>
        <source>%1 · points: %2 (%3)</source>
        <translation>%1 · puntos: %2 (%3)</translation>
    </message>
    <message>
        <source>%1 · points: %2 (the numbers as written, in the base frame)</source>
        <translation>%1 · puntos: %2 (los números tal como están escritos, en el sistema de la base)</translation>
    </message>
    <message>
        <source>Choose the CT fiducials and the same fiducials in the base frame.</source>
        <translation>Elija los fiduciales de TC y los mismos fiduciales en el sistema de la base.</translation>
    </message>
    <message>
        <source>FRE %L1 mm · fiducials used: %2%3. %4</source>
        <translation>FRE %L1 mm · fiduciales usados: %2%3. %4</translation>
    </message>
    <message>
        <source>, left out: %1</source>
        <translation>, excluidos: %1</translation>
    </message>
</context>
<context>
    <name>coil::ui::MainWindow</name>
    <message>
        <source>Import landmarks</source>
        <translation>Importar puntos de referencia</translation>
    </message>
    <message>
        <source>Landmarks (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt *.xyz);;All files (*)</source>
        <translation>Puntos de referencia (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt *.xyz);;Todos los archivos (*)</translation>
    </message>
    <message>
        <source>Import anatomy</source>
        <translation>Importar anatomía</translation>
    </message>
    <message>
        <source>Meshes and CT volumes (*.stl *.ply *.obj *.vtp *.vtk *.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz);;All files (*)</source>
        <translation>Mallas y volúmenes de TC (*.stl *.ply *.obj *.vtp *.vtk *.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz);;Todos los archivos (*)</translation>
    </message>
    <message>
        <source>Replay session</source>
        <translation>Reproducir sesión</translation>
    </message>
    <message>
        <source>CoilPilot sessions (*.coilsession);;All files (*)</source>
        <translation>Sesiones de CoilPilot (*.coilsession);;Todos los archivos (*)</translation>
    </message>
    <message>
        <source>Keyboard</source>
        <translation>Teclado</translation>
    </message>
    <message>
        <source>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Esc&lt;/b&gt;&lt;/td&gt;&lt;td&gt;E-stop, from any state&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F5 / Space / F6&lt;/b&gt;&lt;/td&gt;&lt;td&gt;start, pause, resume tracing&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;M&lt;/b&gt;&lt;/td&gt;&lt;td&gt;manual contact on or off&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;← → ↑ ↓&lt;/b&gt;&lt;/td&gt;&lt;td&gt;jog the tip across the tool, in the view&apos;s frame&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Page Up / Down&lt;/b&gt;&lt;/td&gt;&lt;td&gt;jog along the tool, toward / away from the tissue&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;+ / −&lt;/b&gt;&lt;/td&gt;&lt;td&gt;jog step larger / smaller&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;X&lt;/b&gt;, then &lt;b&gt;Q/A W/S E/D&lt;/b&gt;&lt;/td&gt;&lt;td&gt;expert: chamber 1, 2, 3 up / down&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;&lt;p&gt;Motion stops when the key is released or the window loses focus.&lt;/p&gt;</source>
        <translation>&lt;table&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Esc&lt;/b&gt;&lt;/td&gt;&lt;td&gt;parada de emergencia, desde cualquier estado&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;F5 / Espacio / F6&lt;/b&gt;&lt;/td&gt;&lt;td&gt;iniciar, pausar, reanudar el trazado&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;M&lt;/b&gt;&lt;/td&gt;&lt;td&gt;activar o desactivar el contacto manual&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;← → ↑ ↓&lt;/b&gt;&lt;/td&gt;&lt;td&gt;mover la punta transversalmente a la herramienta, en el sistema de la vista&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;Re Pág / Av Pág&lt;/b&gt;&lt;/td&gt;&lt;td&gt;mover a lo largo de la herramienta, hacia el tejido / alejándose de él&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;+ / −&lt;/b&gt;&lt;/td&gt;&lt;td&gt;paso mayor / menor&lt;/td&gt;&lt;/tr&gt;&lt;tr&gt;&lt;td&gt;&lt;b&gt;X&lt;/b&gt;, luego &lt;b&gt;Q/A W/S E/D&lt;/b&gt;&lt;/td&gt;&lt;td&gt;experto: cámara 1, 2, 3 arriba / abajo&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;&lt;p&gt;El movimiento se detiene al soltar la tecla o cuando la ventana pierde el foco.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>About CoilPilot</source>
        <translation>Acerca de CoilPilot</translation>
    </message>
    <message>
        <source>&lt;b&gt;CoilPilot %1&lt;/b&gt;&lt;p&gt;Bench console for a soft robotic catheter that implants coiled anchors into the beating heart.&lt;/p&gt;</source>
        <translation>&lt;b&gt;CoilPilot %1&lt;/b&gt;&lt;p&gt;Consola de banco para un catéter robótico blando que implanta anclajes en espiral en el corazón latiente.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>CoilPilot — replay of %1</source>
        <translation>CoilPilot — reproducción de %1</translation>
    </message>
    <message>
        <source>CoilPilot</source>
        <translation>CoilPilot</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <translation>PARADA DE EMERGENCIA</translation>
    </message>
    <message>
        <source>Stop every pump now (Esc), from any state</source>
        <translation>Detener todas las bombas ya (Esc), desde cualquier estado</translation>
    </message>
    <message>
        <source>Reset E-stop</source>
        <translation>Rearmar la parada</translation>
    </message>
    <message>
        <source>E-STOP — pumps stopped and latched · make the bench safe, then Reset E-stop</source>
        <translation>PARADA DE EMERGENCIA — bombas detenidas y bloqueadas · asegure el banco y luego «Rearmar la parada»</translation>
    </message>
    <message>
        <source>&amp;Start tracing</source>
        <translation>&amp;Iniciar trazado</translation>
    </message>
    <message>
        <source>&amp;Pause</source>
        <translation>&amp;Pausa</translation>
    </message>
    <message>
        <source>&amp;Resume</source>
        <translation>&amp;Reanudar</translation>
    </message>
    <message>
        <source>&amp;Manual contact</source>
        <translation>Contacto &amp;manual</translation>
    </message>
    <message>
        <source>E&amp;xpert: chambers</source>
        <translation>E&amp;xperto: cámaras</translation>
    </message>
    <message>
        <source>Control</source>
        <translation>Control</translation>
    </message>
    <message>
        <source>Front</source>
        <translation>Frontal</translation>
    </message>
    <message>
        <source>Top</source>
        <translation>Superior</translation>
    </message>
    <message>
        <source>Along tool</source>
        <translation>Eje de la herramienta</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Archivo</translation>
    </message>
    <message>
        <source>Import &amp;landmarks…</source>
        <translation>Importar &amp;puntos de referencia…</translation>
    </message>
    <message>
        <source>Import &amp;anatomy…</source>
        <translation>Importar &amp;anatomía…</translation>
    </message>
    <message>
        <source>&amp;Measure implants…</source>
        <translation>&amp;Medir implantes…</translation>
    </message>
    <message>
        <source>&amp;Replay session…</source>
        <translation>&amp;Reproducir sesión…</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Salir</translation>
    </message>
    <message>
        <source>&amp;Control</source>
        <translation>&amp;Control</translation>
    </message>
    <message>
        <source>&amp;Vent chambers</source>
        <translation>&amp;Vaciar cámaras</translation>
    </message>
    <message>
        <source>Every chamber to zero at the controller&apos;s safe rate (the robot at rest)</source>
        <translation>Todas las cámaras a cero al ritmo seguro del controlador (el robot en reposo)</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ver</translation>
    </message>
    <message>
        <source>&amp;Reset view</source>
        <translation>&amp;Restablecer vista</translation>
    </message>
    <message>
        <source>&amp;Language</source>
        <translation>&amp;Idioma</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>Ay&amp;uda</translation>
    </message>
    <message>
        <source>&amp;Keyboard</source>
        <translation>&amp;Teclado</translation>
    </message>
    <message>
        <source>&amp;About CoilPilot</source>
        <translation>&amp;Acerca de CoilPilot</translation>
    </message>
    <message>
        <source>Close the loop on projected target %1, then contact by keyboard</source>
        <translation>Cerrar el lazo sobre el objetivo proyectado %1 y luego hacer contacto con el teclado</translation>
    </message>
    <message>
        <source>Abort</source>
        <translation>Abortar</translation>
    </message>
    <message>
        <source>Stop the procedure: SAFE HOLD, no motion until checked again</source>
        <translation>Detener el procedimiento: RETENCIÓN SEGURA, sin movimiento hasta volver a comprobar</translation>
    </message>
    <message>
        <source>Turn handle (sim)</source>
        <translation>Girar el mango (sim.)</translation>
    </message>
    <message>
        <source>On the simulated bench: the operator&apos;s hands turning the delivery handle</source>
        <translation>En el banco simulado: las manos del operador girando el mango de liberación</translation>
    </message>
    <message>
        <source>Device</source>
        <translation>Dispositivo</translation>
    </message>
    <message>
        <source>State</source>
        <translation>Estado</translation>
    </message>
    <message>
        <source>Detail</source>
        <translation>Detalle</translation>
    </message>
    <message>
        <source>Procedure</source>
        <translation>Procedimiento</translation>
    </message>
    <message>
        <source>Devices</source>
        <translation>Dispositivos</translation>
    </message>
    <message>
        <source>Tip error</source>
        <translation>Error de la punta</translation>
    </message>
    <message>
        <source>Handle torque</source>
        <translation>Par en el mango</translation>
    </message>
    <message>
        <source>Messages</source>
        <translation>Mensajes</translation>
    </message>
    <message>
        <source>kPa</source>
        <translation>kPa</translation>
    </message>
    <message>
        <source>set 1</source>
        <translation>consigna 1</translation>
    </message>
    <message>
        <source>set 2</source>
        <translation>consigna 2</translation>
    </message>
    <message>
        <source>set 3</source>
        <translation>consigna 3</translation>
    </message>
    <message>
        <source>chamber 1</source>
        <translation>cámara 1</translation>
    </message>
    <message>
        <source>chamber 2</source>
        <translation>cámara 2</translation>
    </message>
    <message>
        <source>chamber 3</source>
        <translation>cámara 3</translation>
    </message>
    <message>
        <source>mm</source>
        <translation>mm</translation>
    </message>
    <message>
        <source>tip error</source>
        <translation>error de la punta</translation>
    </message>
    <message>
        <source>N·mm</source>
        <translation>N·mm</translation>
    </message>
    <message>
        <source>torque</source>
        <translation>par</translation>
    </message>
    <message>
        <source>preload</source>
        <translation>precarga</translation>
    </message>
    <message>
        <source>expected peak</source>
        <translation>pico esperado</translation>
    </message>
    <message>
        <source>REPLAY — %1 · a recorded session: nothing here moves the robot</source>
        <translation>REPRODUCCIÓN — %1 · una sesión grabada: nada de aquí mueve el robot</translation>
    </message>
    <message>
        <source>Replay</source>
        <translation>Reproducción</translation>
    </message>
    <message>
        <source>Path</source>
        <translation>Trayectoria</translation>
    </message>
    <message>
        <source>Goals</source>
        <translation>Metas</translation>
    </message>
    <message>
        <source>Step</source>
        <translation>Paso</translation>
    </message>
    <message>
        <source>Next</source>
        <translation>Siguiente</translation>
    </message>
    <message>
        <source>Tip</source>
        <translation>Punta</translation>
    </message>
    <message>
        <source>Anchor</source>
        <translation>Anclaje</translation>
    </message>
    <message>
        <source>Contact</source>
        <translation>Contacto</translation>
    </message>
    <message>
        <source>%1 (recorded)</source>
        <translation>%1 (grabado)</translation>
    </message>
    <message>
        <source>no path</source>
        <translation>sin trayectoria</translation>
    </message>
    <message>
        <source>step %L1 mm</source>
        <translation>paso %L1 mm</translation>
    </message>
    <message>
        <source>IDLE</source>
        <translation>INACTIVO</translation>
    </message>
    <message>
        <source>AUTO</source>
        <translation>AUTO</translation>
    </message>
    <message>
        <source>MANUAL</source>
        <translation>MANUAL</translation>
    </message>
    <message>
        <source>HOLD</source>
        <translation>RETENCIÓN</translation>
    </message>
    <message>
        <source>SAFE HOLD</source>
        <translation>RETENCIÓN SEGURA</translation>
    </message>
    <message>
        <source>Idle</source>
        <comment>anchor procedure state</comment>
        <translation>Inactivo</translation>
    </message>
    <message>
        <source>Ready</source>
        <comment>anchor procedure state</comment>
        <translation>Listo</translation>
    </message>
    <message>
        <source>Planned</source>
        <comment>anchor procedure state</comment>
        <translation>Planificado</translation>
    </message>
    <message>
        <source>Load</source>
        <comment>anchor procedure state</comment>
        <translation>Carga</translation>
    </message>
    <message>
        <source>Navigate</source>
        <comment>anchor procedure state</comment>
        <translation>Navegación</translation>
    </message>
    <message>
        <source>Contact</source>
        <comment>anchor procedure state</comment>
        <translation>Contacto</translation>
    </message>
    <message>
        <source>Implant</source>
        <comment>anchor procedure state</comment>
        <translation>Implantación</translation>
    </message>
    <message>
        <source>Verify</source>
        <comment>anchor procedure state</comment>
        <translation>Verificación</translation>
    </message>
    <message>
        <source>Done</source>
        <comment>anchor procedure state</comment>
        <translation>Terminado</translation>
    </message>
    <message>
        <source>Safe hold</source>
        <comment>anchor procedure state</comment>
        <translation>Retención segura</translation>
    </message>
    <message>
        <source>disconnected</source>
        <translation>desconectado</translation>
    </message>
    <message>
        <source>connected</source>
        <translation>conectado</translation>
    </message>
    <message>
        <source>streaming</source>
        <translation>transmitiendo</translation>
    </message>
    <message>
        <source>fault</source>
        <translation>fallo</translation>
    </message>
    <message>
        <source>Check bench</source>
        <translation>Comprobar el banco</translation>
    </message>
    <message>
        <source>Plan anchors</source>
        <translation>Planificar anclajes</translation>
    </message>
    <message>
        <source>Load anchor 1</source>
        <translation>Cargar el anclaje 1</translation>
    </message>
    <message>
        <source>Navigate</source>
        <translation>Navegar</translation>
    </message>
    <message>
        <source>Navigating…</source>
        <translation>Navegando…</translation>
    </message>
    <message>
        <source>Implant</source>
        <translation>Implantar</translation>
    </message>
    <message>
        <source>Turn the handle…</source>
        <translation>Gire el mango…</translation>
    </message>
    <message>
        <source>Finish</source>
        <translation>Finalizar</translation>
    </message>
    <message>
        <source>Load anchor %1</source>
        <translation>Cargar el anclaje %1</translation>
    </message>
    <message>
        <source>New run</source>
        <translation>Nueva serie</translation>
    </message>
    <message>
        <source>%1 of %2 → target %3 · %4</source>
        <translation>%1 de %2 → objetivo %3 · %4</translation>
    </message>
    <message>
        <source>Done · anchors implanted: %1</source>
        <translation>Terminado · anclajes implantados: %1</translation>
    </message>
    <message>
        <source> · preload reached</source>
        <translation> · precarga alcanzada</translation>
    </message>
    <message>
        <source> · %L1 N·mm</source>
        <translation> · %L1 N·mm</translation>
    </message>
    <message>
        <source>plate not tracked</source>
        <translation>placa no seguida</translation>
    </message>
    <message>
        <source>in contact · about %L1 N</source>
        <translation>en contacto · unos %L1 N</translation>
    </message>
    <message>
        <source>%L1 mm clear</source>
        <translation>%L1 mm de separación</translation>
    </message>
    <message>
        <source>ANCHOR %1 IMPLANTED</source>
        <translation>ANCLAJE %1 IMPLANTADO</translation>
    </message>
    <message>
        <source>tracker — Hz</source>
        <translation>seguimiento — Hz</translation>
    </message>
    <message>
        <source>Ready</source>
        <translation>Listo</translation>
    </message>
    <message>
        <source>Start tracing, or go to a target</source>
        <translation>Inicie el trazado o vaya a un objetivo</translation>
    </message>
    <message>
        <source>no tracker data</source>
        <translation>sin datos de seguimiento</translation>
    </message>
    <message>
        <source>tracker %L1 Hz</source>
        <translation>seguimiento %L1 Hz</translation>
    </message>
    <message>
        <source>%L1 fps</source>
        <translation>%L1 fps</translation>
    </message>
    <message>
        <source>Closing on target %1</source>
        <translation>Acercándose al objetivo %1</translation>
    </message>
    <message>
        <source>Manual contact follows on arrival</source>
        <translation>Al llegar sigue el contacto manual</translation>
    </message>
    <message>
        <source>Tracing goal %1 of %2</source>
        <translation>Trazando la meta %1 de %2</translation>
    </message>
    <message>
        <source>Pause (Space) to stop</source>
        <translation>Pausa (Espacio) para detener</translation>
    </message>
    <message>
        <source>Expert: single chambers</source>
        <translation>Experto: cámaras individuales</translation>
    </message>
    <message>
        <source>Manual contact</source>
        <translation>Contacto manual</translation>
    </message>
    <message>
        <source>Q/A, W/S, E/D drive chambers 1, 2, 3</source>
        <translation>Q/A, W/S, E/D mueven las cámaras 1, 2, 3</translation>
    </message>
    <message>
        <source>Jog: arrows, Page Up/Down</source>
        <translation>Mover: flechas, Re Pág/Av Pág</translation>
    </message>
    <message>
        <source>Holding</source>
        <translation>Retenido</translation>
    </message>
    <message>
        <source>Safe hold</source>
        <translation>Retención segura</translation>
    </message>
    <message>
        <source>See the messages, fix the cause, then Reset</source>
        <translation>Lea los mensajes, corrija la causa y luego rearme</translation>
    </message>
    <message>
        <source>Make the bench safe, then Reset E-stop</source>
        <translation>Asegure el banco y luego «Rearmar la parada»</translation>
    </message>
    <message>
        <source>loop — Hz</source>
        <translation>lazo — Hz</translation>
    </message>
    <message>
        <source> · EXPERT</source>
        <translation> · EXPERTO</translation>
    </message>
    <message>
        <source>MANUAL · EXPERT — Q/A W/S E/D: chambers 1–3 · Esc: E-STOP</source>
        <translation>MANUAL · EXPERTO — Q/A W/S E/D: cámaras 1–3 · Esc: PARADA DE EMERGENCIA</translation>
    </message>
    <message>
        <source>MANUAL CONTACT — arrows: across the tool · PgUp/PgDn: along it · +/−: step · Esc: E-STOP</source>
        <translation>CONTACTO MANUAL — flechas: transversal a la herramienta · Re Pág/Av Pág: a lo largo · +/−: paso · Esc: PARADA DE EMERGENCIA</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <comment>the emergency stop button: large, at most two short lines</comment>
        <translation>PARADA DE
EMERGENCIA</translation>
    </message>
    <message>
        <source>%L1 landmarks, %L2 points, %L3 mm</source>
        <translation>%L1 puntos de referencia · %L2 puntos · %L3 mm</translation>
    </message>
    <message>
        <source>Set up &amp;devices…</source>
        <translation>Configurar &amp;dispositivos…</translation>
    </message>
    <message>
        <source>stand-off </source>
        <translation>separación </translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>stand-off: as drawn</source>
        <translation>separación: según el plan</translation>
    </message>
    <message>
        <source>Trace this far clear of the plate&apos;s swept volume: the path moves along the plate&apos;s normal at Start (0: as drawn)</source>
        <translation>Trazar a esta distancia del volumen barrido por la placa: la trayectoria se desplaza a lo largo de la normal de la placa al iniciar (0: según el plan)</translation>
    </message>
    <message>
        <source>Clearance</source>
        <translation>Holgura</translation>
    </message>
    <message>
        <source>watching the plate…</source>
        <translation>observando la placa…</translation>
    </message>
    <message>
        <source>unchecked: no plate</source>
        <translation>sin comprobar: sin placa</translation>
    </message>
    <message>
        <source>clear by %L1 mm</source>
        <translation>libre por %L1 mm</translation>
    </message>
    <message>
        <source>%L1 clear</source>
        <translation>%L1 libres</translation>
    </message>
    <message>
        <source>%L1 within %L2 mm</source>
        <translation>%L1 a menos de %L2 mm</translation>
    </message>
    <message>
        <source>%L1 inside</source>
        <translation>%L1 dentro</translation>
    </message>
    <message>
        <source>Too close to the tissue</source>
        <translation>Demasiado cerca del tejido</translation>
    </message>
    <message>
        <source>Tracing was refused: the path comes too close to the plate&apos;s swept volume. Trace anyway, allowing contact?</source>
        <translation>Trazado rechazado: la trayectoria se acerca demasiado al volumen barrido por la placa. ¿Trazar de todos modos, permitiendo el contacto?</translation>
    </message>
    <message>
        <source>Going to target %1 was refused: it is too close to the plate&apos;s swept volume. Go anyway, allowing contact?</source>
        <translation>Ir al objetivo %1 rechazado: está demasiado cerca del volumen barrido por la placa. ¿Ir de todos modos, permitiendo el contacto?</translation>
    </message>
    <message>
        <source>Trace anyway</source>
        <translation>Trazar de todos modos</translation>
    </message>
    <message>
        <source>Go anyway</source>
        <translation>Ir de todos modos</translation>
    </message>
    <message>
        <source>&amp;Calibrate</source>
        <translation>&amp;Calibrar</translation>
    </message>
    <message>
        <source>&amp;Actuator…</source>
        <translation>&amp;Actuador…</translation>
    </message>
    <message>
        <source>Sweep the chambers with the tip tracked and fit the balloon constants (the paper&apos;s Fig. 3c)</source>
        <translation>Barrer las cámaras con la punta rastreada y ajustar las constantes del balón (la Fig. 3c del artículo)</translation>
    </message>
    <message>
        <source>&amp;Tracker…</source>
        <translation>&amp;Rastreador…</translation>
    </message>
    <message>
        <source>Move through poses and register the tracker to the robot (trackerToBase)</source>
        <translation>Recorrer posturas y registrar el rastreador con el robot (trackerToBase)</translation>
    </message>
    <message>
        <source>T&amp;orque…</source>
        <translation>&amp;Par…</translation>
    </message>
    <message>
        <source>Capture the handle&apos;s counts against a reference torque and fit the counts-to-torque calibration</source>
        <translation>Capturar las cuentas del mango frente a un par de referencia y ajustar la calibración de cuentas a par</translation>
    </message>
    <message>
        <source>Export report into</source>
        <translation>Exportar el informe en</translation>
    </message>
    <message>
        <source>&amp;Export report…</source>
        <translation>&amp;Exportar informe…</translation>
    </message>
    <message>
        <source>A page of the session&apos;s figures (HTML, PNG, SVG and JSON) in a folder of its own</source>
        <translation>Una página con las figuras de la sesión (HTML, PNG, SVG y JSON) en una carpeta propia</translation>
    </message>
    <message>
        <source>Anatomy in &amp;full detail</source>
        <translation>Anatomía con &amp;todo detalle</translation>
    </message>
    <message>
        <source>Draw every triangle of the anatomy mesh (the frames per second in the status bar show what it costs); off: reduced for display on import</source>
        <translation>Dibujar cada triángulo de la malla anatómica (los fotogramas por segundo de la barra de estado muestran lo que cuesta); desactivado: reducida para la visualización al importar</translation>
    </message>
    <message>
        <source>Resume (F6): tracing from goal %1 of %2</source>
        <translation>Reanudar (F6): trazado desde la meta %1 de %2</translation>
    </message>
    <message>
        <source>Resume (F6): closing on target %1</source>
        <translation>Reanudar (F6): acercamiento al objetivo %1</translation>
    </message>
    <message>
        <source>Resume (F6): back to manual contact</source>
        <translation>Reanudar (F6): volver al contacto manual</translation>
    </message>
    <message>
        <source>Nothing to resume: start again, or go to a target</source>
        <translation>Nada que reanudar: empiece de nuevo o vaya a un objetivo</translation>
    </message>
    <message>
        <source>Venting: the window closes when every chamber is at rest</source>
        <translation>Vaciando: la ventana se cierra cuando todas las cámaras estén en reposo</translation>
    </message>
    <message>
        <source>&amp;User guide</source>
        <translation>&amp;Guía de usuario</translation>
    </message>
    <message>
        <source>&amp;Close replay</source>
        <translation>&amp;Cerrar la reproducción</translation>
    </message>
    <message>
        <source>&amp;Panels</source>
        <translation>&amp;Paneles</translation>
    </message>
    <message>
        <source>Re&amp;set layout</source>
        <translation>Restablecer la &amp;disposición</translation>
    </message>
    <message>
        <source>Every panel back, in its first place and size for this screen</source>
        <translation>Cada panel de vuelta a su lugar y tamaño iniciales para esta pantalla</translation>
    </message>
    <message>
        <source>Chamber pressures</source>
        <translation>Presiones de las cámaras</translation>
    </message>
    <message>
        <source>dashed: set point</source>
        <translation>discontinua: consigna</translation>
    </message>
    <message>
        <source>Go to target</source>
        <translation>Ir al objetivo</translation>
    </message>
    <message>
        <source>%v / %m · paused</source>
        <translation>%v / %m · en pausa</translation>
    </message>
    <message>
        <source>%v / %m · stopped</source>
        <translation>%v / %m · detenido</translation>
    </message>
    <message>
        <source>%v / %m · done</source>
        <translation>%v / %m · terminado</translation>
    </message>
    <message>
        <source>loop %L1 Hz</source>
        <translation>bucle %L1 Hz</translation>
    </message>
    <message>
        <source>%1 · %L2 missed/min</source>
        <translation>%1 · %L2 perdidos/min</translation>
    </message>
    <message>
        <source>p99 lateness %L1 ms</source>
        <translation>retraso p99 %L1 ms</translation>
    </message>
    <message>
        <source>(%L1, %L2, %L3) mm</source>
        <translation>(%L1; %L2; %L3) mm</translation>
    </message>
    <message>
        <source>Jog by keyboard; %L1 mm sideways on the plate per mm along the tool</source>
        <translation>Desplazar con el teclado; %L1 mm laterales en la placa por mm a lo largo de la herramienta</translation>
    </message>
    <message>
        <source>Sess&amp;ions…</source>
        <translation>Ses&amp;iones…</translation>
    </message>
    <message>
        <source>model c ×%L1 ×%L2 ×%L3</source>
        <translation>modelo c ×%L1 ×%L2 ×%L3</translation>
    </message>
    <message>
        <source>The controller&apos;s model as learnt from the tracked tip (planner.adaptation), beside the profile&apos;s:</source>
        <translation>El modelo del controlador tal como lo ha aprendido de la punta medida (planner.adaptation), junto al del perfil:</translation>
    </message>
    <message>
        <source>chamber %1: open-end correction c ×%L2 of the profile&apos;s, deflated length ℓ0 %3%L4 mm</source>
        <translation>cámara %1: corrección de extremo abierto c ×%L2 de la del perfil, longitud desinflada ℓ0 %3%L4 mm</translation>
    </message>
    <message>
        <source>tip offset (%L1, %L2, %L3) mm</source>
        <translation>desplazamiento de la punta (%L1; %L2; %L3) mm</translation>
    </message>
</context>
<context>
    <name>coil::ui::MeasureDialog</name>
    <message>
        <source>Open</source>
        <translation>Abrir</translation>
    </message>
    <message>
        <source>Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp)</source>
        <translation>Imágenes (*.png *.jpg *.jpeg *.tif *.tiff *.bmp)</translation>
    </message>
    <message>
        <source>Targets (*.json)</source>
        <translation>Objetivos (*.json)</translation>
    </message>
    <message>
        <source>Calibration (*.json)</source>
        <translation>Calibración (*.json)</translation>
    </message>
    <message>
        <source>Save report</source>
        <translation>Guardar el informe</translation>
    </message>
    <message>
        <source>JSON (*.json)</source>
        <translation>JSON (*.json)</translation>
    </message>
    <message>
        <source>Save overlay</source>
        <translation>Guardar la superposición</translation>
    </message>
    <message>
        <source>PNG (*.png)</source>
        <translation>PNG (*.png)</translation>
    </message>
    <message>
        <source>Measure implants</source>
        <translation>Medir implantes</translation>
    </message>
    <message>
        <source>Photo</source>
        <translation>Foto</translation>
    </message>
    <message>
        <source>a top view of the plate with the ArUco marker</source>
        <translation>una vista superior de la placa con el marcador ArUco</translation>
    </message>
    <message>
        <source>Marker side</source>
        <translation>Lado del marcador</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>Plan targets</source>
        <translation>Objetivos del plan</translation>
    </message>
    <message>
        <source>optional: targets from the plan (coilpilot.targets/1)</source>
        <translation>opcional: objetivos del plan (coilpilot.targets/1)</translation>
    </message>
    <message>
        <source>Calibration</source>
        <translation>Calibración</translation>
    </message>
    <message>
        <source>optional: the camera&apos;s calibration (coilpilot.camera/1)</source>
        <translation>opcional: la calibración de la cámara (coilpilot.camera/1)</translation>
    </message>
    <message>
        <source>Open…</source>
        <translation>Abrir…</translation>
    </message>
    <message>
        <source>Measuring…</source>
        <translation>Midiendo…</translation>
    </message>
    <message>
        <source>Measure</source>
        <translation>Medir</translation>
    </message>
    <message>
        <source>Anchor</source>
        <translation>Anclaje</translation>
    </message>
    <message>
        <source>Target</source>
        <translation>Objetivo</translation>
    </message>
    <message>
        <source>Error (mm)</source>
        <translation>Error (mm)</translation>
    </message>
    <message>
        <source>Anchor x, y (mm)</source>
        <translation>Anclaje x; y (mm)</translation>
    </message>
    <message>
        <source>Target x, y (mm)</source>
        <translation>Objetivo x; y (mm)</translation>
    </message>
    <message>
        <source>Save report…</source>
        <translation>Guardar el informe…</translation>
    </message>
    <message>
        <source>Save overlay…</source>
        <translation>Guardar la superposición…</translation>
    </message>
    <message>
        <source>Anchors implanted in this session: %1. The measurement is kept with them.</source>
        <translation>Anclajes implantados en esta sesión: %1. La medición se guarda con ellos.</translation>
    </message>
    <message>
        <source>No anchors implanted in this session yet.</source>
        <translation>Todavía no se ha implantado ningún anclaje en esta sesión.</translation>
    </message>
    <message>
        <source>Choose a photo of the plate first.</source>
        <translation>Elija primero una foto de la placa.</translation>
    </message>
    <message>
        <source>No photo measured yet.</source>
        <translation>Todavía no se ha medido ninguna foto.</translation>
    </message>
    <message>
        <source>No measurement.</source>
        <translation>Sin medición.</translation>
    </message>
    <message>
        <source>Anchors: %1 · targets: %2 (%3). Error mean %4 mm, median %5, min %6, max %7. Anchors unmatched: %8.</source>
        <translation>Anclajes: %1 · objetivos: %2 (%3). Error medio %4 mm, mediana %5, mín. %6, máx. %7. Anclajes sin emparejar: %8.</translation>
    </message>
    <message>
        <source>targets from the plan</source>
        <translation>objetivos del plan</translation>
    </message>
    <message>
        <source>targets from the photo</source>
        <translation>objetivos de la foto</translation>
    </message>
    <message>
        <source>%1, %2</source>
        <comment>x, y</comment>
        <extracomment>a point on the plate, x and y; German and Spanish write decimal commas, so not &quot;, &quot;</extracomment>
        <translation>%1; %2</translation>
    </message>
    <message>
        <source>Show diagnostics…</source>
        <translation>Mostrar diagnóstico…</translation>
    </message>
    <message>
        <source>Measurement diagnostics</source>
        <translation>Diagnóstico de la medición</translation>
    </message>
    <message>
        <source>Candidates</source>
        <translation>Candidatos</translation>
    </message>
    <message>
        <source>Top view</source>
        <translation>Vista superior</translation>
    </message>
    <message>
        <source>Search</source>
        <translation>Búsqueda</translation>
    </message>
    <message>
        <source>Top view (px)</source>
        <translation>Vista superior (px)</translation>
    </message>
    <message>
        <source>Plate (mm)</source>
        <translation>Placa (mm)</translation>
    </message>
    <message>
        <source>Area (mm²)</source>
        <translation>Área (mm²)</translation>
    </message>
    <message>
        <source>Contrast (grey levels)</source>
        <translation>Contraste (niveles de gris)</translation>
    </message>
    <message>
        <source>Reason</source>
        <translation>Motivo</translation>
    </message>
    <message>
        <source>Rejected (%1)</source>
        <translation>Descartados (%1)</translation>
    </message>
    <message>
        <source>Actual pixels (scroll)</source>
        <translation>Píxeles reales (desplazar)</translation>
    </message>
</context>
<context>
    <name>coil::ui::MessageLogModel</name>
    <message>
        <source>info</source>
        <translation>info</translation>
    </message>
    <message>
        <source>warning</source>
        <translation>aviso</translation>
    </message>
    <message>
        <source>error</source>
        <translation>error</translation>
    </message>
    <message>
        <source>Time</source>
        <translation>Tiempo</translation>
    </message>
    <message>
        <source>Level</source>
        <translation>Nivel</translation>
    </message>
    <message>
        <source>Message</source>
        <translation>Mensaje</translation>
    </message>
</context>
<context>
    <name>coil::ui::ReplayBar</name>
    <message>
        <source>Pause</source>
        <translation>Pausa</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>Reproducir</translation>
    </message>
    <message>
        <source>Play or pause (Space)</source>
        <translation>Reproducir o pausar (Espacio)</translation>
    </message>
    <message>
        <source>◀ Event</source>
        <translation>◀ Evento</translation>
    </message>
    <message>
        <source>Event ▶</source>
        <translation>Evento ▶</translation>
    </message>
    <message>
        <source>Drag to scrub through the session</source>
        <translation>Arrastre para recorrer la sesión</translation>
    </message>
    <message>
        <source>Jump to a recorded event</source>
        <translation>Saltar a un evento grabado</translation>
    </message>
    <message>
        <source>%L1×</source>
        <comment>playback speed</comment>
        <translation>%L1×</translation>
    </message>
    <message>
        <source>Playback speed; the session&apos;s own time runs at this rate</source>
        <translation>Velocidad de reproducción; el tiempo propio de la sesión avanza a este ritmo</translation>
    </message>
</context>
<context>
    <name>coil::ui::SceneView</name>
    <message>
        <source>&lt;h2&gt;3D view unavailable&lt;/h2&gt;&lt;p&gt;%1.&lt;/p&gt;&lt;p&gt;The console works without it; run it on a display with OpenGL (for example under Xvfb with Mesa) to see the robot.&lt;/p&gt;</source>
        <translation>&lt;h2&gt;Vista 3D no disponible&lt;/h2&gt;&lt;p&gt;%1.&lt;/p&gt;&lt;p&gt;La consola funciona sin ella; ejecútela en una pantalla con OpenGL (por ejemplo, con Xvfb y Mesa) para ver el robot.&lt;/p&gt;</translation>
    </message>
</context>
<context>
    <name>coil::ui::SessionsDialog</name>
    <message>
        <source>Sessions</source>
        <translation>Sesiones</translation>
    </message>
    <message>
        <source>Started</source>
        <translation>Inicio</translation>
    </message>
    <message>
        <source>Runs</source>
        <translation>Ejecuciones</translation>
    </message>
    <message>
        <source>Length</source>
        <translation>Duración</translation>
    </message>
    <message>
        <source>Size</source>
        <translation>Tamaño</translation>
    </message>
    <message>
        <source>File</source>
        <translation>Archivo</translation>
    </message>
    <message>
        <source>Delete chosen…</source>
        <translation>Borrar las elegidas…</translation>
    </message>
    <message>
        <source>Delete sessions</source>
        <translation>Borrar sesiones</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>desconocido</translation>
    </message>
    <message>
        <source>%1 (recording now)</source>
        <translation>%1 (grabándose)</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>1 session</source>
        <translation>1 sesión</translation>
    </message>
    <message>
        <source>%1 sessions</source>
        <translation>%1 sesiones</translation>
    </message>
    <message>
        <source>Delete %1 (%2)? They cannot be replayed or reported afterwards.</source>
        <translation>¿Borrar %1 (%2)? Después no podrán reproducirse ni informarse.</translation>
    </message>
    <message>
        <source>unreadable</source>
        <translation>ilegible</translation>
    </message>
    <message>
        <source>%1 in %2, %3 in all; %4 free on its disk.</source>
        <translation>%1 en %2, %3 en total; %4 libres en su disco.</translation>
    </message>
    <message>
        <source>Deleted: %1.</source>
        <translation>Borradas: %1.</translation>
    </message>
    <message>
        <source>Deleted: %1; not deleted: %2</source>
        <translation>Borradas: %1; sin borrar: %2</translation>
    </message>
</context>
<context>
    <name>coil::ui::StripChart</name>
    <message>
        <source>last %L1 s</source>
        <translation>últimos %L1 s</translation>
    </message>
</context>
<context>
    <name>coil::ui::SweepPlot</name>
    <message>
        <source>swept pressure (kPa)</source>
        <translation>presión barrida (kPa)</translation>
    </message>
    <message>
        <source>tip displacement (mm)</source>
        <translation>desplazamiento de la punta (mm)</translation>
    </message>
    <message>
        <source>all chambers</source>
        <translation>todas las cámaras</translation>
    </message>
    <message>
        <source>chamber 1</source>
        <translation>cámara 1</translation>
    </message>
    <message>
        <source>chamber 2</source>
        <translation>cámara 2</translation>
    </message>
    <message>
        <source>chamber 3</source>
        <translation>cámara 3</translation>
    </message>
    <message>
        <source>chambers 2+3</source>
        <translation>cámaras 2+3</translation>
    </message>
    <message>
        <source>chambers 1+3</source>
        <translation>cámaras 1+3</translation>
    </message>
    <message>
        <source>chambers 1+2</source>
        <translation>cámaras 1+2</translation>
    </message>
</context>
<context>
    <name>coil::ui::TipMap</name>
    <message>
        <source>x in the base frame (mm)</source>
        <translation>x en el sistema de la base (mm)</translation>
    </message>
    <message>
        <source>y (mm)</source>
        <translation>y (mm)</translation>
    </message>
    <message>
        <source>planned (model)</source>
        <translation>prevista (modelo)</translation>
    </message>
    <message>
        <source>model tip</source>
        <translation>punta según el modelo</translation>
    </message>
    <message>
        <source>tracked tip</source>
        <translation>punta rastreada</translation>
    </message>
</context>
<context>
    <name>coil::ui::TorquePlot</name>
    <message>
        <source>Hall counts (ADC counts)</source>
        <translation>cuentas Hall (cuentas del ADC)</translation>
    </message>
    <message>
        <source>reference torque (N·mm)</source>
        <translation>par de referencia (N·mm)</translation>
    </message>
    <message>
        <source>captured pairs</source>
        <translation>pares capturados</translation>
    </message>
    <message>
        <source>fit, degree %1</source>
        <translation>ajuste, grado %1</translation>
    </message>
    <message>
        <source>tissue preload</source>
        <translation>precarga en tejido</translation>
    </message>
</context>
<context>
    <name>coil::ui::TorqueWizard</name>
    <message>
        <source>choose the reference file first</source>
        <translation>elija primero el archivo de referencia</translation>
    </message>
    <message>
        <source>Capturing: the handle settles, then its counts are averaged over a steady hold…</source>
        <translation>Capturando: el mango se estabiliza y luego se promedian sus cuentas durante una retención estable…</translation>
    </message>
    <message>
        <source>Not captured: %1</source>
        <translation>No capturado: %1</translation>
    </message>
    <message>
        <source>Captured: %1 ± %2 counts at %3 N·mm.</source>
        <translation>Capturado: %1 ± %2 cuentas a %3 N·mm.</translation>
    </message>
    <message>
        <source>sensor</source>
        <translation>sensor</translation>
    </message>
    <message>
        <source>file</source>
        <translation>archivo</translation>
    </message>
    <message>
        <source>typed</source>
        <translation>tecleado</translation>
    </message>
    <message>
        <source>Degree %1 over %2 pairs: RMS residual %3 N·mm, max %4 N·mm; monotonic over the range.</source>
        <translation>Grado %1 sobre %2 pares: residuo RMS %3 N·mm, máx. %4 N·mm; monótono en todo el rango.</translation>
    </message>
    <message>
        <source>The range, %1 to %2 N·mm, covers the tissue preload (%3 N·mm).</source>
        <translation>El rango, de %1 a %2 N·mm, cubre la precarga en tejido (%3 N·mm).</translation>
    </message>
    <message>
        <source>The range, %1 to %2 N·mm, does not cover the tissue preload (%3 N·mm).</source>
        <translation>El rango, de %1 a %2 N·mm, no cubre la precarga en tejido (%3 N·mm).</translation>
    </message>
    <message>
        <source>No pairs yet: capture holds from no torque to past the tissue preload (%1 N·mm).</source>
        <translation>Aún no hay pares: capture retenciones desde par nulo hasta más allá de la precarga en tejido (%1 N·mm).</translation>
    </message>
    <message>
        <source>Cannot save: %1</source>
        <translation>No se puede guardar: %1</translation>
    </message>
    <message>
        <source>The reference sensor&apos;s log</source>
        <translation>El registro del sensor de referencia</translation>
    </message>
    <message>
        <source>Reference log (timeS,torqueNmm) (*.csv);;All files (*)</source>
        <translation>Registro de referencia (timeS,torqueNmm) (*.csv);;Todos los archivos (*)</translation>
    </message>
    <message>
        <source>Save the calibrated bench profile</source>
        <translation>Guardar el perfil de banco calibrado</translation>
    </message>
    <message>
        <source>Bench profile (*.json)</source>
        <translation>Perfil de banco (*.json)</translation>
    </message>
    <message>
        <source>Saved to %1. Start the console with it (--profile) to use it.</source>
        <translation>Guardado en %1. Inicie la consola con él (--profile) para usarlo.</translation>
    </message>
    <message>
        <source>Not saved: %1</source>
        <translation>No guardado: %1</translation>
    </message>
    <message>
        <source>Calibrate the torque handle</source>
        <translation>Calibrar el mango de par</translation>
    </message>
    <message>
        <source>Capture a hold</source>
        <translation>Capturar una retención</translation>
    </message>
    <message>
        <source>Simulated reference sensor</source>
        <translation>Sensor de referencia simulado</translation>
    </message>
    <message>
        <source>The simulator&apos;s fixture holds the torque below; its reference sensor reads it</source>
        <translation>El útil del simulador mantiene el par indicado abajo; su sensor de referencia lo mide</translation>
    </message>
    <message>
        <source>Fixture torque:</source>
        <translation>Par del útil:</translation>
    </message>
    <message>
        <source>Typed value</source>
        <translation>Valor tecleado</translation>
    </message>
    <message>
        <source>Reference reads:</source>
        <translation>La referencia marca:</translation>
    </message>
    <message>
        <source>Reference file</source>
        <translation>Archivo de referencia</translation>
    </message>
    <message>
        <source>a log of timeS,torqueNmm rows: their mean</source>
        <translation>un registro de filas timeS,torqueNmm: su media</translation>
    </message>
    <message>
        <source>&amp;Browse…</source>
        <translation>E&amp;xaminar…</translation>
    </message>
    <message>
        <source>&amp;Capture</source>
        <translation>Ca&amp;pturar</translation>
    </message>
    <message>
        <source>Let the handle settle for 0.3 s, then average its counts over 0.5 s</source>
        <translation>Dejar que el mango se estabilice 0,3 s y luego promediar sus cuentas durante 0,5 s</translation>
    </message>
    <message>
        <source>Counts</source>
        <translation>Cuentas</translation>
    </message>
    <message>
        <source>± counts</source>
        <translation>± cuentas</translation>
    </message>
    <message>
        <source>Reference (N·mm)</source>
        <translation>Referencia (N·mm)</translation>
    </message>
    <message>
        <source>± N·mm</source>
        <translation>± N·mm</translation>
    </message>
    <message>
        <source>Residual (N·mm)</source>
        <translation>Residuo (N·mm)</translation>
    </message>
    <message>
        <source>Source</source>
        <translation>Origen</translation>
    </message>
    <message>
        <source>&amp;Delete pair</source>
        <translation>&amp;Borrar par</translation>
    </message>
    <message>
        <source>Degree:</source>
        <translation>Grado:</translation>
    </message>
    <message>
        <source>Save &amp;as…</source>
        <translation>Guardar &amp;como…</translation>
    </message>
    <message>
        <source>C&amp;lose</source>
        <translation>C&amp;errar</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <comment>the emergency stop button: large, at most two short lines</comment>
        <translation>PARADA DE EMERGENCIA</translation>
    </message>
    <message>
        <source>Stop every pump now (Esc), from any state</source>
        <translation>Detener todas las bombas ya (Esc), desde cualquier estado</translation>
    </message>
</context>
<context>
    <name>coil::ui::TrackerWizard</name>
    <message>
        <source>&lt;p&gt;&lt;b&gt;What will move:&lt;/b&gt; the robot goes through %1 poses spread over its workspace, the chambers between %L2 and %L3 kPa (clear of the plate&apos;s swept volume when a plate is tracked), and holds each until the tracker has averaged at least 80 frames of the tip.&lt;/p&gt;&lt;p&gt;The model&apos;s tips are then registered to the tracked tips (with the actuator&apos;s constants fitted alongside, so that the model&apos;s error does not bias the mounting): the new trackerToBase. A registration needs at least %4 usable poses that are not nearly coplanar. Esc or the E-STOP stops everything at once.&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Qué se moverá:&lt;/b&gt; el robot recorre %1 posturas repartidas por su espacio de trabajo, con las cámaras entre %L2 y %L3 kPa (lejos del volumen barrido de la placa si se rastrea una), y mantiene cada una hasta que el rastreador ha promediado al menos 80 imágenes de la punta.&lt;/p&gt;&lt;p&gt;Después las puntas del modelo se registran con las puntas rastreadas (ajustando a la vez las constantes del actuador, para que el error del modelo no sesgue el montaje): el nuevo trackerToBase. Un registro necesita al menos %4 posturas útiles que no sean casi coplanares. Esc o la PARADA DE EMERGENCIA lo detienen todo al instante.&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Tracker registration: %1 poses</source>
        <translation>Registro del rastreador: %1 posturas</translation>
    </message>
    <message>
        <source>Exclude</source>
        <translation>Excluir</translation>
    </message>
    <message>
        <source>Not registered: %1. Nothing can be saved; include poses again, or run again.</source>
        <translation>Sin registrar: %1. No se puede guardar nada; vuelva a incluir posturas o repita la ejecución.</translation>
    </message>
    <message>
        <source>%1 of %2 poses registered. FRE %L3 mm, leave-one-out TRE %L4 mm.
The new trackerToBase moves %L5 mm and %L6° from the profile&apos;s (a tip at the poses moves %L7 mm).</source>
        <translation>%1 de %2 posturas registradas. FRE %L3 mm, TRE dejando una fuera %L4 mm.
El nuevo trackerToBase se desplaza %L5 mm y %L6° respecto al del perfil (una punta en las posturas se desplaza %L7 mm).</translation>
    </message>
    <message>
        <source>Calibrate the tracker</source>
        <translation>Calibrar el rastreador</translation>
    </message>
    <message>
        <source>Poses</source>
        <translation>Posturas</translation>
    </message>
    <message>
        <source>How many poses to register: at least %1</source>
        <translation>Cuántas posturas registrar: al menos %1</translation>
    </message>
    <message>
        <source>Pose</source>
        <translation>Postura</translation>
    </message>
    <message>
        <source>Pressures (kPa)</source>
        <translation>Presiones (kPa)</translation>
    </message>
    <message>
        <source>Frames</source>
        <translation>Imágenes</translation>
    </message>
    <message>
        <source>Residual (mm)</source>
        <translation>Residuo (mm)</translation>
    </message>
    <message>
        <source>Leave-one-out TRE (mm)</source>
        <translation>TRE dejando una fuera (mm)</translation>
    </message>
</context>
</TS>
