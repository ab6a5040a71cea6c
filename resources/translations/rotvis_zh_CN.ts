<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="zh_CN" sourcelanguage="en">
<context>
    <name>Application</name>
    <message>
        <source>the calibration has no turntable axes: take them first with the wizard Auxiliary cameras and axes</source>
        <translation>标定中没有转轴：请先用向导“辅助相机与转轴”标定</translation>
    </message>
    <message>
        <source>{section}: stale since {since} ({because}); take it again with its wizard</source>
        <translation>{section}：自 {since} 起已失效（{because}）；请用其向导重新标定</translation>
    </message>
    <message>
        <source>the {format} format holds the whole rig: it takes no camera</source>
        <translation>{format} 格式包含整个装置：不针对单台相机</translation>
    </message>
    <message>
        <source>camera {camera}: its intrinsics are for {expected} px images, its images here are {size} px: intrinsics of another camera or resolution? (calibrate it on these images with the wizard Camera intrinsics)</source>
        <translation>相机 {camera}：其内参对应 {expected} px 的图像，而此处的图像为 {size} px：是其他相机或其他分辨率的内参吗？（请用向导“相机内参”在这些图像上标定）</translation>
    </message>
    <message>
        <source>{name} is outside the set&apos;s folder{more}: rotvis reads only the set&apos;s own files (copy them into the set&apos;s folder)</source>
        <translation>{name} 在图像集文件夹之外{more}：rotvis 只读取图像集自己的文件（请将它们复制到图像集文件夹中）</translation>
    </message>
    <message>
        <source>camera {camera} has no pose in {reference}: take the rig shots with the wizard Auxiliary cameras and axes</source>
        <translation>相机 {camera} 在 {reference} 中没有位姿：请用向导“辅助相机与转轴”拍摄相机组图像</translation>
    </message>
    <message>
        <source>{count} file(s) outside the set&apos;s folder were read: {files}</source>
        <translation>读取了图像集文件夹之外的 {count} 个文件：{files}</translation>
    </message>
    <message>
        <source>no intrinsics for camera {camera}: calibration.yaml has those of {cameras} only; calibrate {camera} first with the wizard Camera intrinsics</source>
        <translation>没有相机 {camera} 的内参：calibration.yaml 只有 {cameras} 的内参；请先用向导“相机内参”标定 {camera}</translation>
    </message>
    <message>
        <source>no intrinsics for camera {camera}: calibrate it first with the wizard Camera intrinsics</source>
        <translation>没有相机 {camera} 的内参：请先用向导“相机内参”标定</translation>
    </message>
    <message>
        <source>the sweep covers only {low:g} to {high:g} deg: the distance is uncertain to ±{std_mm:.2f} mm; {wider_low:g} to {wider_high:g} deg in steps of {step:g} would give ±{better_mm:.3f} mm if the board stays in view (the offset wizard&apos;s planner)</source>
        <translation>扫描仅覆盖 {low:g} 到 {high:g}°：距离的不确定度为 ±{std_mm:.2f} mm；若标定板始终在视野内，{wider_low:g} 到 {wider_high:g}°、步长 {step:g}° 的扫描可达 ±{better_mm:.3f} mm（见光心偏距向导的规划器）</translation>
    </message>
    <message>
        <source>camera {camera}: Kalibr&apos;s radtan distortion has no {coefficient} (it is {value:.6g} here): for a file Kalibr takes, calibrate this camera again in the Camera intrinsics wizard with the distortion model without k3, then export</source>
        <translation>相机 {camera}：Kalibr 的 radtan 畸变模型没有 {coefficient}（此处为 {value:.6g}）：要得到 Kalibr 可用的文件，请在“相机内参”向导中选择不含 k3 的畸变模型重新标定该相机，然后再导出</translation>
    </message>
</context>
<context>
    <name>AxesWizard</name>
    <message>
        <source>Auxiliary cameras and axes</source>
        <translation>辅助相机与转轴</translation>
    </message>
</context>
<context>
    <name>CameraViews</name>
    <message>
        <source>no image</source>
        <translation>无图像</translation>
    </message>
</context>
<context>
    <name>CapturePage</name>
    <message>
        <source>Aim and capture</source>
        <translation>瞄准与采集</translation>
    </message>
    <message>
        <source>Turn the camera towards the target, look, and capture one or more frames of each position.</source>
        <translation>将相机转向靶标，查看画面，并为每个点位采集一帧或多帧图像。</translation>
    </message>
    <message>
        <source>Place the simulated target</source>
        <translation>放置仿真靶标</translation>
    </message>
    <message>
        <source>Turn and look</source>
        <translation>转动并查看</translation>
    </message>
    <message>
        <source>No image yet</source>
        <translation>尚无图像</translation>
    </message>
    <message>
        <source>Capture</source>
        <translation>采集</translation>
    </message>
    <message>
        <source>distance (mm)</source>
        <translation>距离 (mm)</translation>
    </message>
    <message>
        <source>azimuth</source>
        <translation>方位角</translation>
    </message>
    <message>
        <source>elevation</source>
        <translation>仰角</translation>
    </message>
    <message>
        <source>Simulated target</source>
        <translation>仿真靶标</translation>
    </message>
    <message>
        <source>{step_deg:g}°</source>
        <translation>{step_deg:g}°</translation>
    </message>
    <message>
        <source>◀ pan −</source>
        <translation>◀ 方位 −</translation>
    </message>
    <message>
        <source>pan + ▶</source>
        <translation>方位 + ▶</translation>
    </message>
    <message>
        <source>▼ tilt −</source>
        <translation>▼ 俯仰 −</translation>
    </message>
    <message>
        <source>tilt + ▲</source>
        <translation>俯仰 + ▲</translation>
    </message>
    <message>
        <source>Target (circle grid)</source>
        <translation>靶标（圆点阵列）</translation>
    </message>
    <message>
        <source>pan (deg)</source>
        <translation>方位 (°)</translation>
    </message>
    <message>
        <source>tilt (deg)</source>
        <translation>俯仰 (°)</translation>
    </message>
    <message>
        <source>Turntable</source>
        <translation>转台</translation>
    </message>
    <message>
        <source>Jog by</source>
        <translation>点动步长</translation>
    </message>
    <message>
        <source>Position</source>
        <translation>点位</translation>
    </message>
    <message>
        <source>Accuracy (mm, one sigma)</source>
        <translation>精度（毫米，一倍标准差）</translation>
    </message>
    <message>
        <source>Captured</source>
        <translation>已采集</translation>
    </message>
    <message>
        <source>The simulated target stands at [{point_mm}] mm; the turntable readings point at it.</source>
        <translation>仿真靶标位于 [{point_mm}] mm；转台读数已指向它。</translation>
    </message>
    <message>
        <source>No camera: {reason}</source>
        <translation>没有相机：{reason}</translation>
    </message>
    <message>
        <source>Turning…</source>
        <translation>正在转动…</translation>
    </message>
    <message>
        <source>the target is in view ({dots} dots)</source>
        <translation>靶标在视野内（{dots} 个圆点）</translation>
    </message>
    <message>
        <source>the whole target is not in view</source>
        <translation>靶标未完整处于视野内</translation>
    </message>
    <message>
        <source>At pan {pan_deg:.2f}, tilt {tilt_deg:.2f} deg: {found}.</source>
        <translation>方位 {pan_deg:.2f}°、俯仰 {tilt_deg:.2f}° 处：{found}。</translation>
    </message>
    <message>
        <source>Name the position first.</source>
        <translation>请先为点位命名。</translation>
    </message>
    <message>
        <source>Planning the shots of this position…</source>
        <translation>正在规划此位置的拍摄…</translation>
    </message>
    <message>
        <source>this position&apos;s own shots</source>
        <translation>此位置自身的拍摄</translation>
    </message>
    <message>
        <source>Even {shots} shots give {sigma_mm:.3f} mm here: {share:.0f} % of its variance comes from {what}.</source>
        <translation>即使拍摄 {shots} 次，此处也只能达到 {sigma_mm:.3f} 毫米：其方差的 {share:.0f} % 来自{what}。</translation>
    </message>
    <message>
        <source>One shot of this position reaches</source>
        <translation>此位置拍摄一次即可达到</translation>
    </message>
    <message>
        <source>{shots} shots of this position reach</source>
        <translation>此位置拍摄 {shots} 次可达到</translation>
    </message>
    <message>
        <source>{limit_mm:g} mm (σ {sigma_mm:.3f} mm, written at most {at_most_mm:.3f} mm 19 times in 20).</source>
        <translation>{limit_mm:g} 毫米（σ {sigma_mm:.3f} 毫米，20 次中有 19 次写入的值不超过 {at_most_mm:.3f} 毫米）。</translation>
    </message>
    <message>
        <source>{name} has {taken}: reached.</source>
        <translation>{name} 已拍摄 {taken} 次：已达到。</translation>
    </message>
    <message>
        <source>{name} has {taken} of them.</source>
        <translation>{name} 已拍摄其中 {taken} 次。</translation>
    </message>
    <message>
        <source>{name} at pan {pan_deg:.2f}, tilt {tilt_deg:.2f}</source>
        <translation>{name}：方位 {pan_deg:.2f}°，俯仰 {tilt_deg:.2f}°</translation>
    </message>
    <message>
        <source>localization: {sentence}</source>
        <translation>定位：{sentence}</translation>
    </message>
</context>
<context>
    <name>ChainView</name>
    <message>
        <source>Auxiliary cameras&apos; rig</source>
        <translation>辅助相机组</translation>
    </message>
    <message>
        <source>Main camera&apos;s registration</source>
        <translation>主相机配准</translation>
    </message>
    <message>
        <source>Pan and tilt axes</source>
        <translation>方位轴与俯仰轴</translation>
    </message>
    <message>
        <source>Optical centre to pan axis</source>
        <translation>光心到方位轴</translation>
    </message>
    <message>
        <source>Alignment on the pan axis (optional)</source>
        <translation>对准方位轴（可选）</translation>
    </message>
    <message>
        <source>Positions</source>
        <translation>点位</translation>
    </message>
    <message>
        <source>Intrinsics of {camera}</source>
        <translation>{camera} 的内参</translation>
    </message>
    <message>
        <source>Needs: a chessboard shown to the camera in 15 to 20 poses, or a saved image set.</source>
        <translation>需要：向相机展示棋盘格 15 到 20 个姿态，或一个已保存的图像集。</translation>
    </message>
    <message>
        <source>Needs: the auxiliary cameras&apos; intrinsics. Taken with the axes.</source>
        <translation>需要：各辅助相机的内参。与转轴一起标定。</translation>
    </message>
    <message>
        <source>Needs: the rig and the main camera&apos;s intrinsics. Taken with the axes.</source>
        <translation>需要：相机组和主相机的内参。与转轴一起标定。</translation>
    </message>
    <message>
        <source>Needs: the intrinsics of every camera. The rig, the registration and the axes are taken together.</source>
        <translation>需要：每台相机的内参。相机组、配准和转轴一起标定。</translation>
    </message>
    <message>
        <source>Needs: the main camera&apos;s intrinsics.</source>
        <translation>需要：主相机的内参。</translation>
    </message>
    <message>
        <source>Needs: the offset. Moving the camera makes the registration, the axes and the offset stale: take the axes again afterwards.</source>
        <translation>需要：光心偏距。移动相机会使配准、转轴和光心偏距失效：之后须重新标定转轴。</translation>
    </message>
    <message>
        <source>Needs: the intrinsics and the axes, neither stale.</source>
        <translation>需要：内参和转轴，且均未失效。</translation>
    </message>
    <message>
        <source>not done</source>
        <translation>未完成</translation>
    </message>
    <message>
        <source>done</source>
        <translation>已完成</translation>
    </message>
    <message>
        <source>stale</source>
        <translation>已失效</translation>
    </message>
    <message>
        <source>done (simulated)</source>
        <translation>已完成（仿真）</translation>
    </message>
    <message>
        <source>Camera intrinsics</source>
        <translation>相机内参</translation>
    </message>
    <message>
        <source>Auxiliary cameras and axes</source>
        <translation>辅助相机与转轴</translation>
    </message>
    <message>
        <source>Omnidirectional localization</source>
        <translation>全方位定位</translation>
    </message>
    <message>
        <source>Calibration, step by step</source>
        <translation>标定步骤</translation>
    </message>
    <message>
        <source>Step</source>
        <translation>步骤</translation>
    </message>
    <message>
        <source>State</source>
        <translation>状态</translation>
    </message>
    <message>
        <source>Stale since {since}: {because}</source>
        <translation>自 {since} 起失效：{because}</translation>
    </message>
    <message>
        <source>calibration.yaml does not read: see the results.</source>
        <translation>calibration.yaml 无法读取：见结果。</translation>
    </message>
    <message>
        <source>Every step is done: the rig is calibrated.</source>
        <translation>所有步骤均已完成：装置已标定。</translation>
    </message>
    <message>
        <source>Next: take {step} again ({because}).</source>
        <translation>下一步：重新进行{step}（{because}）。</translation>
    </message>
    <message>
        <source>Next: {step}.</source>
        <translation>下一步：{step}。</translation>
    </message>
    <message>
        <source>Open {wizard}…</source>
        <translation>打开{wizard}…</translation>
    </message>
</context>
<context>
    <name>ExportDialog</name>
    <message>
        <source>Export</source>
        <translation>导出</translation>
    </message>
    <message>
        <source>OpenCV (FileStorage)</source>
        <translation>OpenCV（FileStorage 格式）</translation>
    </message>
    <message>
        <source>ROS (camera_info)</source>
        <translation>ROS（camera_info 格式）</translation>
    </message>
    <message>
        <source>ROS (camera_info), every camera, into a folder</source>
        <translation>ROS（camera_info 格式），所有相机，写入一个文件夹</translation>
    </message>
    <message>
        <source>URDF: the rig, with its pan and tilt joints</source>
        <translation>URDF：整个装置，含方位与俯仰关节</translation>
    </message>
    <message>
        <source>ROS 2 static transforms (launch file): every camera</source>
        <translation>ROS 2 静态坐标变换（launch 文件）：所有相机</translation>
    </message>
    <message>
        <source>Kalibr camchain: every camera</source>
        <translation>Kalibr camchain：所有相机</translation>
    </message>
    <message>
        <source>OpenCV (FileStorage): every camera, with R and T</source>
        <translation>OpenCV（FileStorage）：所有相机，含 R 和 T</translation>
    </message>
    <message>
        <source>Browse…</source>
        <translation>浏览…</translation>
    </message>
    <message>
        <source>Export results that are stale (their inputs changed since)</source>
        <translation>导出已失效的结果（其输入在此后已改变）</translation>
    </message>
    <message>
        <source>Camera</source>
        <translation>相机</translation>
    </message>
    <message>
        <source>Format</source>
        <translation>格式</translation>
    </message>
    <message>
        <source>Export into the folder</source>
        <translation>导出到文件夹</translation>
    </message>
    <message>
        <source>URDF (*.urdf);;All files (*)</source>
        <translation>URDF (*.urdf);;所有文件 (*)</translation>
    </message>
    <message>
        <source>YAML (*.yaml *.yml);;All files (*)</source>
        <translation>YAML (*.yaml *.yml);;所有文件 (*)</translation>
    </message>
    <message>
        <source>File</source>
        <translation>文件</translation>
    </message>
    <message>
        <source>Stale, written as asked: {sections}.</source>
        <translation>已失效，按要求写出：{sections}。</translation>
    </message>
    <message>
        <source>Export to</source>
        <translation>导出到</translation>
    </message>
    <message>
        <source>YAML, XML or JSON (*.yaml *.yml *.xml *.json);;All files (*)</source>
        <translation>YAML、XML 或 JSON (*.yaml *.yml *.xml *.json);;所有文件 (*)</translation>
    </message>
    <message>
        <source>Folder</source>
        <translation>文件夹</translation>
    </message>
    <message>
        <source>The calibration has no camera intrinsics to export yet.</source>
        <translation>标定结果中还没有可导出的相机内参。</translation>
    </message>
    <message>
        <source>Written into {path}: {files}.</source>
        <translation>已写入 {path}：{files}。</translation>
    </message>
    <message>
        <source>Written to {path}.</source>
        <translation>已写入 {path}。</translation>
    </message>
</context>
<context>
    <name>FitPage</name>
    <message>
        <source>Calibrating the rig and the axes</source>
        <translation>正在标定相机组与转轴</translation>
    </message>
    <message>
        <source>Intrinsics, the rig (chained, then jointly), the registration, the axes (the circle fits and the joint fit).</source>
        <translation>内参、相机组（先链式求解，再联合优化）、配准、转轴（圆拟合与联合拟合）。</translation>
    </message>
    <message>
        <source>axes</source>
        <translation>转轴</translation>
    </message>
    <message>
        <source>axes: the intrinsics of {cameras} are calibrated from the set&apos;s own views; those in calibration.yaml are kept</source>
        <translation>转轴：{cameras} 的内参由该图像集自身的视图标定；calibration.yaml 中已有的内参保留不变</translation>
    </message>
    <message>
        <source>The turntable turns, the cameras take the boards; then the rig (chained, then jointly), the registration and the axes on the cameras&apos; intrinsics from calibration.yaml.</source>
        <translation>转台转动，各相机拍摄标定板；随后基于 calibration.yaml 中各相机的内参，求解相机组（先链式，再联合）、配准与转轴。</translation>
    </message>
</context>
<context>
    <name>GuideDialog</name>
    <message>
        <source>The calibration, step by step</source>
        <translation>标定步骤指南</translation>
    </message>
    <message>
        <source>&lt;h3&gt;The calibration, step by step&lt;/h3&gt;&lt;p&gt;The main window lists every step with its state: &lt;i&gt;not done&lt;/i&gt;, &lt;i&gt;done&lt;/i&gt;, &lt;i&gt;stale&lt;/i&gt; (an input changed since: take it again) or &lt;i&gt;done (simulated)&lt;/i&gt; (from the digital twin&apos;s images). &lt;b&gt;Next&lt;/b&gt; opens the wizard of the first step still needed.&lt;/p&gt;&lt;ol&gt;&lt;li&gt;&lt;b&gt;Camera intrinsics&lt;/b&gt;, for the main camera and each auxiliary camera: show a chessboard to the camera in 15 to 20 poses (tilted, near the corners of the image), or choose a saved image set.&lt;/li&gt;&lt;li&gt;&lt;b&gt;Auxiliary cameras and axes&lt;/b&gt;: the four auxiliary cameras watch a chessboard on the turntable while it turns. It gives the cameras&apos; rig, the main camera&apos;s registration in it, and the pan and tilt axes. Needs the intrinsics of every camera.&lt;/li&gt;&lt;li&gt;&lt;b&gt;Optical centre to pan axis&lt;/b&gt;: a pan sweep of the main camera gives the distance of its optical centre from the pan axis and the move that puts it on the axis. Needs the main camera&apos;s intrinsics. &lt;b&gt;Aligning&lt;/b&gt; (with a motorized stage, or by hand and Verify) moves the camera: the registration, the axes and the offset become stale, so take the axes again afterwards.&lt;/li&gt;&lt;li&gt;&lt;b&gt;Omnidirectional localization&lt;/b&gt;: aim at a circle-grid target from each position, capture, and locate it; compare with reference distances. Needs the intrinsics and the axes, neither stale.&lt;/li&gt;&lt;/ol&gt;&lt;h4&gt;Stopping&lt;/h4&gt;&lt;p&gt;&lt;b&gt;Stop all axes&lt;/b&gt; (the red button of the main window, or {shortcut} in any window) halts every axis at once. The frames taken so far are kept. Nothing moves again until you press &lt;b&gt;Allow motion&lt;/b&gt; or start a step in a wizard. Closing a wizard while it works asks first.&lt;/p&gt;&lt;h4&gt;Results&lt;/h4&gt;&lt;p&gt;The results panel summarizes each section with its one-sigma uncertainty; &lt;b&gt;Raw file&lt;/b&gt; shows calibration.yaml as written, &lt;b&gt;Report&lt;/b&gt; writes an HTML report, &lt;b&gt;Export&lt;/b&gt; writes OpenCV and ROS files. Image sets are kept in the project folder and never deleted.&lt;/p&gt;&lt;h4&gt;Without hardware&lt;/h4&gt;&lt;p&gt;The simulated rig (the digital twin) stands in for the turntable and the cameras; everything taken with it is marked simulated.&lt;/p&gt;</source>
        <translation>&lt;h3&gt;标定步骤指南&lt;/h3&gt;&lt;p&gt;主窗口列出每个步骤及其状态：&lt;i&gt;未完成&lt;/i&gt;、&lt;i&gt;已完成&lt;/i&gt;、&lt;i&gt;已失效&lt;/i&gt;（此后某个输入已改变：须重新进行）或&lt;i&gt;已完成（仿真）&lt;/i&gt;（来自数字孪生的图像）。&lt;b&gt;下一步&lt;/b&gt;打开仍需进行的第一个步骤的向导。&lt;/p&gt;&lt;ol&gt;&lt;li&gt;&lt;b&gt;相机内参&lt;/b&gt;，主相机和每台辅助相机各一次：向相机展示棋盘格 15 到 20 个姿态（倾斜，靠近图像的角落），或选择一个已保存的图像集。&lt;/li&gt;&lt;li&gt;&lt;b&gt;辅助相机与转轴&lt;/b&gt;：四台辅助相机在转台转动时观察转台上的棋盘格。得到相机组、主相机在其中的配准，以及方位轴和俯仰轴。需要每台相机的内参。&lt;/li&gt;&lt;li&gt;&lt;b&gt;光心到方位轴&lt;/b&gt;：主相机的一次方位扫描给出其光心到方位轴的距离，以及使光心落到轴上的移动量。需要主相机的内参。&lt;b&gt;对准&lt;/b&gt;（用电动位移台，或手动移动后点“验证”）会移动相机：配准、转轴和光心偏距随之失效，之后须重新标定转轴。&lt;/li&gt;&lt;li&gt;&lt;b&gt;全方位定位&lt;/b&gt;：从每个点位瞄准圆点阵列靶标，拍摄并定位；可与参考距离比较。需要内参和转轴，且均未失效。&lt;/li&gt;&lt;/ol&gt;&lt;h4&gt;停止&lt;/h4&gt;&lt;p&gt;&lt;b&gt;停止所有轴&lt;/b&gt;（主窗口的红色按钮，或在任何窗口中按 {shortcut}）立即停止所有轴。已拍摄的帧均保留。在您按下&lt;b&gt;允许运动&lt;/b&gt;或在向导中开始一个步骤之前，任何轴都不会再运动。向导工作时关闭它会先询问。&lt;/p&gt;&lt;h4&gt;结果&lt;/h4&gt;&lt;p&gt;结果面板汇总每个部分及其 1σ 不确定度；&lt;b&gt;原始文件&lt;/b&gt;显示写入的 calibration.yaml，&lt;b&gt;报告&lt;/b&gt;写出 HTML 报告，&lt;b&gt;导出&lt;/b&gt;写出 OpenCV 和 ROS 文件。图像集保存在项目文件夹中，从不删除。&lt;/p&gt;&lt;h4&gt;没有硬件时&lt;/h4&gt;&lt;p&gt;仿真装置（数字孪生）代替转台和相机；用它拍摄的一切都标记为仿真。&lt;/p&gt;</translation>
    </message>
</context>
<context>
    <name>HardwareDialog</name>
    <message>
        <source>Hardware</source>
        <translation>硬件</translation>
    </message>
    <message>
        <source>empty: a one-axis turntable</source>
        <translation>留空：单轴转台</translation>
    </message>
    <message>
        <source>Turntable</source>
        <translation>转台</translation>
    </message>
    <message>
        <source>Driver</source>
        <translation>驱动</translation>
    </message>
    <message>
        <source>Port</source>
        <translation>端口</translation>
    </message>
    <message>
        <source>Pan axis (controller&apos;s name)</source>
        <translation>方位轴（控制器中的轴名）</translation>
    </message>
    <message>
        <source>Tilt axis (controller&apos;s name)</source>
        <translation>俯仰轴（控制器中的轴名）</translation>
    </message>
    <message>
        <source>Motorized stage under the main camera</source>
        <translation>主相机下方的电动位移台</translation>
    </message>
    <message>
        <source>Axis along the camera&apos;s x</source>
        <translation>沿相机 x 方向的轴</translation>
    </message>
    <message>
        <source>Axis along the camera&apos;s z (optical axis)</source>
        <translation>沿相机 z 方向（光轴）的轴</translation>
    </message>
    <message>
        <source>Cameras</source>
        <translation>相机</translation>
    </message>
    <message>
        <source>Source (device index, stream URL or video file)</source>
        <translation>来源（设备编号、视频流 URL 或视频文件）</translation>
    </message>
    <message>
        <source>Camera</source>
        <translation>相机</translation>
    </message>
    <message>
        <source>Pixel format</source>
        <translation>像素格式</translation>
    </message>
    <message>
        <source>Exposure (µs)</source>
        <translation>曝光（µs）</translation>
    </message>
    <message>
        <source>Gain (dB)</source>
        <translation>增益（dB）</translation>
    </message>
    <message>
        <source>Trigger</source>
        <translation>触发</translation>
    </message>
    <message>
        <source>the digital twin&apos;s camera</source>
        <translation>数字孪生的相机</translation>
    </message>
    <message>
        <source>OpenCV (index, stream or file)</source>
        <translation>OpenCV（序号、视频流或文件）</translation>
    </message>
    <message>
        <source>{camera} (as configured)</source>
        <translation>{camera}（按配置）</translation>
    </message>
    <message>
        <source>the camera&apos;s</source>
        <translation>相机自身的</translation>
    </message>
    <message>
        <source>Cameras found</source>
        <translation>找到的相机</translation>
    </message>
    <message>
        <source>Looking for USB and emulated cameras…</source>
        <translation>正在查找 USB 和模拟相机…</translation>
    </message>
    <message>
        <source>Look for network cameras</source>
        <translation>查找网络相机</translation>
    </message>
    <message>
        <source>Asks every network card for GigE cameras (a broadcast)</source>
        <translation>在每块网卡上查找 GigE 相机（广播）</translation>
    </message>
    <message>
        <source>Use as</source>
        <translation>用作</translation>
    </message>
    <message>
        <source>Show a frame</source>
        <translation>显示一帧</translation>
    </message>
    <message>
        <source>Emulated Basler cameras show the digital twin at the turntable&apos;s reading</source>
        <translation>模拟的 Basler 相机显示转台当前读数下的数字孪生</translation>
    </message>
    <message>
        <source>The simulated rig</source>
        <translation>仿真装置</translation>
    </message>
    <message>
        <source>hardware</source>
        <translation>硬件配置</translation>
    </message>
    <message>
        <source>Looking for cameras on the network too…</source>
        <translation>也在网络上查找相机…</translation>
    </message>
    <message>
        <source>{count} cameras found{where}.</source>
        <translation>找到 {count} 台相机{where}。</translation>
    </message>
    <message>
        <source> (network ones too)</source>
        <translation>（包括网络相机）</translation>
    </message>
    <message>
        <source> (USB and emulated; network ones not looked for)</source>
        <translation>（USB 和模拟相机；未查找网络相机）</translation>
    </message>
    <message>
        <source>Grabbing a frame of {camera}…</source>
        <translation>正在采集 {camera} 的一帧…</translation>
    </message>
    <message>
        <source>{camera}: {width} × {height} px, {bits} bits{shown}</source>
        <translation>{camera}：{width} × {height} 像素，{bits} 位{shown}</translation>
    </message>
    <message>
        <source> (shown as 8)</source>
        <translation>（按 8 位显示）</translation>
    </message>
</context>
<context>
    <name>Hint</name>
    <message>
        <source>top left</source>
        <translation>左上角</translation>
    </message>
    <message>
        <source>top</source>
        <translation>上部</translation>
    </message>
    <message>
        <source>top right</source>
        <translation>右上角</translation>
    </message>
    <message>
        <source>left</source>
        <translation>左侧</translation>
    </message>
    <message>
        <source>centre</source>
        <translation>中央</translation>
    </message>
    <message>
        <source>right</source>
        <translation>右侧</translation>
    </message>
    <message>
        <source>bottom left</source>
        <translation>左下角</translation>
    </message>
    <message>
        <source>bottom</source>
        <translation>下部</translation>
    </message>
    <message>
        <source>bottom right</source>
        <translation>右下角</translation>
    </message>
    <message>
        <source>turn the board&apos;s left edge away from the camera</source>
        <translation>将标定板左边缘转离相机</translation>
    </message>
    <message>
        <source>turn the board&apos;s right edge away from the camera</source>
        <translation>将标定板右边缘转离相机</translation>
    </message>
    <message>
        <source>tip the board&apos;s top edge away from the camera</source>
        <translation>将标定板上边缘向后倾离相机</translation>
    </message>
    <message>
        <source>tip the board&apos;s bottom edge away from the camera</source>
        <translation>将标定板下边缘向后倾离相机</translation>
    </message>
    <message>
        <source>Hold the board so that it reaches the {region} of the image.</source>
        <translation>移动标定板，使其到达图像的{region}。</translation>
    </message>
    <message>
        <source>The image is covered; now {tilt} (30 to 40 degrees).</source>
        <translation>图像已覆盖完整；现在请{tilt}（30° 至 40°）。</translation>
    </message>
    <message>
        <source>Good coverage and tilts; take {count} more at varied places and angles.</source>
        <translation>覆盖与倾斜均已足够；请在不同位置和角度再采集 {count} 幅。</translation>
    </message>
    <message>
        <source>Enough views: go on to calibrate.</source>
        <translation>视图已足够：请继续标定。</translation>
    </message>
</context>
<context>
    <name>Intrinsics</name>
    <message>
        <source>Standard: k1, k2, p1, p2, k3</source>
        <translation>标准：k1、k2、p1、p2、k3</translation>
    </message>
    <message>
        <source>Without k3: k1, k2, p1, p2 (what Kalibr&apos;s radtan takes)</source>
        <translation>不含 k3：k1、k2、p1、p2（Kalibr 的 radtan 所用）</translation>
    </message>
    <message>
        <source>Rational: 8 coefficients (wide-angle lenses)</source>
        <translation>有理模型：8 个系数（广角镜头）</translation>
    </message>
</context>
<context>
    <name>IntrinsicsWizard</name>
    <message>
        <source>Camera intrinsics</source>
        <translation>相机内参</translation>
    </message>
</context>
<context>
    <name>JobPage</name>
    <message>
        <source>Cancel</source>
        <translation>取消</translation>
    </message>
    <message>
        <source>Starting…</source>
        <translation>正在启动…</translation>
    </message>
    <message>
        <source>Cancelled.</source>
        <translation>已取消。</translation>
    </message>
    <message>
        <source>Done.</source>
        <translation>完成。</translation>
    </message>
    <message>
        <source>{name}: {sentence}</source>
        <translation>{name}：{sentence}</translation>
    </message>
    <message>
        <source>{taken} of {planned} frames taken are kept in {folder}; the same procedure started again takes only the rest.</source>
        <translation>已拍摄的 {taken}/{planned} 帧保存在 {folder} 中；再次启动同一流程时只拍摄其余的帧。</translation>
    </message>
    <message>
        <source>Stopping…</source>
        <translation>正在停止…</translation>
    </message>
</context>
<context>
    <name>JobWorker</name>
    <message>
        <source>Stopped: every axis was halted where it stood.</source>
        <translation>已停止：所有轴均已在原地停住。</translation>
    </message>
    <message>
        <source>Stopped: every axis was halted where it stood; the frames taken are kept.</source>
        <translation>已停止：所有轴已停在当前位置；已拍摄的帧均保留。</translation>
    </message>
    <message>
        <source>An internal error stopped the work ({error}); the log has the details.</source>
        <translation>内部错误中止了运行（{error}），详情见日志。</translation>
    </message>
</context>
<context>
    <name>LiveFeed</name>
    <message>
        <source>The live view stopped ({error}); the log has the details.</source>
        <translation>实时画面已停止（{error}）；详情见日志。</translation>
    </message>
</context>
<context>
    <name>LivePage</name>
    <message>
        <source>Show the board to the camera</source>
        <translation>将标定板置于相机前</translation>
    </message>
    <message>
        <source>Red cells: no view has reached them yet. Take a view with the button, or let automatic capture take each new pose held still.</source>
        <translation>红色格子：尚无视图覆盖。可用按钮采集一幅视图，或让自动采集在每个新姿态静止时拍摄。</translation>
    </message>
    <message>
        <source>Take this view</source>
        <translation>采集此视图</translation>
    </message>
    <message>
        <source>Take new poses automatically</source>
        <translation>自动采集新姿态</translation>
    </message>
    <message>
        <source>Remove the selected view</source>
        <translation>删除所选视图</translation>
    </message>
    <message>
        <source>Views taken</source>
        <translation>已采集的视图</translation>
    </message>
    <message>
        <source>Focal lengths to (ppm, one sigma)</source>
        <translation>焦距精度（ppm，一倍标准差）</translation>
    </message>
    <message>
        <source>No board in view: nothing taken.</source>
        <translation>视野内没有标定板：未采集。</translation>
    </message>
    <message>
        <source>No view taken yet.</source>
        <translation>尚未拍摄视图。</translation>
    </message>
    <message>
        <source>{views} views; {covered:.0f} % of the image covered; written to {folder}</source>
        <translation>{views} 幅视图；图像覆盖 {covered:.0f} %；已写入 {folder}</translation>
    </message>
    <message>
        <source>From {count} views on, the focal lengths&apos; σ is predicted here, and the view that lowers it most is asked for.</source>
        <translation>拍满 {count} 个视图后，这里会预测焦距的 σ，并提示最能降低它的下一个视图。</translation>
    </message>
    <message>
        <source>The focal lengths to ±{ppm:.0f} ppm (as the calibration will write them at most, 19 times in 20): the {limit:g} ppm asked is met.</source>
        <translation>焦距精度为 ±{ppm:.0f} ppm（标定 20 次中有 19 次写入的值不超过此值）：已达到所要求的 {limit:g} ppm。</translation>
    </message>
    <message>
        <source>{region}, {tilt}</source>
        <translation>{region}，{tilt}</translation>
    </message>
    <message>
        <source>The focal lengths to ±{ppm:.0f} ppm, {limit:g} asked. The view that lowers it most: the board at the {where} (with it ±{next_ppm:.0f} ppm).</source>
        <translation>焦距精度为 ±{ppm:.0f} ppm，要求 {limit:g} ppm。最能降低它的视图：标定板放在图像的{where}（加上它为 ±{next_ppm:.0f} ppm）。</translation>
    </message>
</context>
<context>
    <name>LiveView</name>
    <message>
        <source>{fps:.0f} frames a second; detection {ms:.0f} ms; {found}</source>
        <translation>每秒 {fps:.0f} 帧；检测 {ms:.0f} ms；{found}</translation>
    </message>
    <message>
        <source>target found</source>
        <translation>已找到靶标</translation>
    </message>
    <message>
        <source>no target in view</source>
        <translation>视野内无靶标</translation>
    </message>
</context>
<context>
    <name>LocalizeWizard</name>
    <message>
        <source>Omnidirectional localization</source>
        <translation>全方位定位</translation>
    </message>
</context>
<context>
    <name>LocatePage</name>
    <message>
        <source>Locating</source>
        <translation>正在定位</translation>
    </message>
    <message>
        <source>Every position from its frames, through the calibrated axes.</source>
        <translation>由各点位的图像帧，经已标定的转轴求出每个点位。</translation>
    </message>
    <message>
        <source>localization</source>
        <translation>定位</translation>
    </message>
</context>
<context>
    <name>MainWindow</name>
    <message>
        <source>Rig</source>
        <translation>装置</translation>
    </message>
    <message>
        <source>Hardware…</source>
        <translation>硬件…</translation>
    </message>
    <message>
        <source>Retry</source>
        <translation>重试</translation>
    </message>
    <message>
        <source>Connect the configured hardware again</source>
        <translation>再次连接已配置的硬件</translation>
    </message>
    <message>
        <source>Every axis is stopped. Nothing moves until you allow motion again (or start a step in a wizard).</source>
        <translation>所有轴已停止。在您再次允许运动（或在向导中开始一个步骤）之前，任何轴都不会运动。</translation>
    </message>
    <message>
        <source>Allow motion</source>
        <translation>允许运动</translation>
    </message>
    <message>
        <source>Home the turntable</source>
        <translation>转台回零</translation>
    </message>
    <message>
        <source>Project</source>
        <translation>项目</translation>
    </message>
    <message>
        <source>Change…</source>
        <translation>更改…</translation>
    </message>
    <message>
        <source>Export…</source>
        <translation>导出…</translation>
    </message>
    <message>
        <source>Report…</source>
        <translation>报告…</translation>
    </message>
    <message>
        <source>Raw file…</source>
        <translation>原始文件…</translation>
    </message>
    <message>
        <source>rotvis started on the simulated rig</source>
        <translation>rotvis 已在仿真装置上启动</translation>
    </message>
    <message>
        <source>rotvis started on {rig}</source>
        <translation>rotvis 已在 {rig} 上启动</translation>
    </message>
    <message>
        <source>Wizards</source>
        <translation>向导</translation>
    </message>
    <message>
        <source>calibration.yaml as it is written</source>
        <translation>calibration.yaml 的原始内容</translation>
    </message>
    <message>
        <source>Results so far</source>
        <translation>目前的结果</translation>
    </message>
    <message>
        <source>Log</source>
        <translation>日志</translation>
    </message>
    <message>
        <source>Motion</source>
        <translation>运动</translation>
    </message>
    <message>
        <source>Stop all axes</source>
        <translation>停止所有轴</translation>
    </message>
    <message>
        <source>Halt every axis of the rig now ({shortcut}, in every window)</source>
        <translation>立即停止装置的所有轴（{shortcut}，在任何窗口中）</translation>
    </message>
    <message>
        <source>Guide</source>
        <translation>指南</translation>
    </message>
    <message>
        <source>the saved hardware configuration does not read ({reason}); on the simulated rig</source>
        <translation>保存的硬件配置无法读取（{reason}）；使用仿真装置</translation>
    </message>
    <message>
        <source>the configured hardware did not answer ({reason}); on the simulated rig until it is connected</source>
        <translation>已配置的硬件没有应答（{reason}）；在连接上之前使用仿真装置</translation>
    </message>
    <message>
        <source>rig: {devices}</source>
        <translation>装置：{devices}</translation>
    </message>
    <message>
        <source>rotvis — simulated rig</source>
        <translation>rotvis — 仿真装置</translation>
    </message>
    <message>
        <source>rotvis — {rig}</source>
        <translation>rotvis — {rig}</translation>
    </message>
    <message>
        <source>The configured hardware did not answer: {reason}. On the simulated rig (the digital twin) until it is connected; everything taken with it is marked simulated.</source>
        <translation>已配置的硬件没有应答：{reason}。在连接上之前使用仿真装置（数字孪生）；用它拍摄的一切都标记为仿真。</translation>
    </message>
    <message>
        <source>Simulated rig: the digital twin (no hardware configured). Everything taken with it is marked simulated.</source>
        <translation>仿真装置：数字孪生（未配置硬件）。用它采集的一切数据都标记为仿真。</translation>
    </message>
    <message>
        <source>Connected: {devices}</source>
        <translation>已连接：{devices}</translation>
    </message>
    <message>
        <source>Stop: every axis halted.</source>
        <translation>停止：所有轴已停止。</translation>
    </message>
    <message>
        <source>motion allowed again by the operator</source>
        <translation>操作员已再次允许运动</translation>
    </message>
    <message>
        <source>a wizard is using the rig: close it first</source>
        <translation>有向导正在使用该设备：请先关闭向导</translation>
    </message>
    <message>
        <source>Connecting…</source>
        <translation>正在连接…</translation>
    </message>
    <message>
        <source>turntable homed (axes {axes})</source>
        <translation>转台已回零（轴 {axes}）</translation>
    </message>
    <message>
        <source>Not homed: {reason}</source>
        <translation>未回零：{reason}</translation>
    </message>
    <message>
        <source>not homed: {reason}</source>
        <translation>未回零：{reason}</translation>
    </message>
    <message>
        <source>Not connected: {reason}</source>
        <translation>未连接：{reason}</translation>
    </message>
    <message>
        <source>not connected: {reason}</source>
        <translation>未连接：{reason}</translation>
    </message>
    <message>
        <source>the simulated rig&apos;s axes could not be restored: {reason}</source>
        <translation>无法恢复仿真装置各轴的位置：{reason}</translation>
    </message>
    <message>
        <source>Project folder</source>
        <translation>项目文件夹</translation>
    </message>
    <message>
        <source>calibration.yaml does not read: {reason}. It is left as it is.</source>
        <translation>calibration.yaml 无法读取：{reason}。该文件保持原样。</translation>
    </message>
    <message>
        <source>calibration.yaml is not a rotvis calibration file ({reason}): it is left as it is, and the results are read from and written to {file}.</source>
        <translation>calibration.yaml 不是 rotvis 标定文件（{reason}）：该文件保持原样，结果从 {file} 读取并写入其中。</translation>
    </message>
    <message>
        <source>Nothing calibrated in this project yet.</source>
        <translation>本项目尚未进行任何标定。</translation>
    </message>
    <message>
        <source>{file} does not read: {reason}</source>
        <translation>{file} 无法读取：{reason}</translation>
    </message>
    <message>
        <source>Not marked: {reason}</source>
        <translation>未标记：{reason}</translation>
    </message>
    <message>
        <source>the main camera was moved: the results that depend on its place are stale</source>
        <translation>主相机已移动：依赖其位置的结果已失效</translation>
    </message>
    <message>
        <source>report not written: {reason}</source>
        <translation>报告未写入：{reason}</translation>
    </message>
    <message>
        <source>Report not written: {reason}</source>
        <translation>报告未写入：{reason}</translation>
    </message>
    <message>
        <source>report written to {file}</source>
        <translation>报告已写入 {file}</translation>
    </message>
    <message>
        <source>Report written to {file}</source>
        <translation>报告已写入 {file}</translation>
    </message>
    <message>
        <source>&amp;Project</source>
        <translation>项目(&amp;P)</translation>
    </message>
    <message>
        <source>Change the folder…</source>
        <translation>更改文件夹…</translation>
    </message>
    <message>
        <source>Write the report</source>
        <translation>生成报告</translation>
    </message>
    <message>
        <source>The raw calibration file…</source>
        <translation>原始标定文件…</translation>
    </message>
    <message>
        <source>The main camera was moved…</source>
        <translation>主相机已移动…</translation>
    </message>
    <message>
        <source>Quit</source>
        <translation>退出</translation>
    </message>
    <message>
        <source>&amp;Rig</source>
        <translation>装置(&amp;R)</translation>
    </message>
    <message>
        <source>Show a target on a screen…</source>
        <translation>在屏幕上显示靶标…</translation>
    </message>
    <message>
        <source>&amp;Language</source>
        <translation>语言(&amp;L)</translation>
    </message>
    <message>
        <source>As the system</source>
        <translation>跟随系统</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>帮助(&amp;H)</translation>
    </message>
    <message>
        <source>The calibration, step by step</source>
        <translation>标定步骤指南</translation>
    </message>
    <message>
        <source>About rotvis</source>
        <translation>关于 rotvis</translation>
    </message>
    <message>
        <source>language: {language}</source>
        <translation>语言：{language}</translation>
    </message>
    <message>
        <source>Language: {language}. The wizards open now keep theirs.</source>
        <translation>语言：{language}。当前打开的向导保持原来的语言。</translation>
    </message>
    <message>
        <source>rotvis {version}: calibration of rotating vision measurement systems.</source>
        <translation>rotvis {version}：旋转视觉测量系统的标定。</translation>
    </message>
</context>
<context>
    <name>MeasurePage</name>
    <message>
        <source>Measuring</source>
        <translation>正在测量</translation>
    </message>
    <message>
        <source>The turntable turns, the camera takes the board, the fit finds the axis.</source>
        <translation>转台转动，相机拍摄标定板，拟合求出方位轴。</translation>
    </message>
    <message>
        <source>offset</source>
        <translation>光心偏距</translation>
    </message>
</context>
<context>
    <name>OffsetWizard</name>
    <message>
        <source>Optical centre to pan axis</source>
        <translation>光心到方位轴的距离</translation>
    </message>
</context>
<context>
    <name>OperatorPrompt</name>
    <message>
        <source>At the rig</source>
        <translation>在装置旁</translation>
    </message>
    <message>
        <source>{request}.</source>
        <translation>{request}。</translation>
    </message>
    <message>
        <source>Continue</source>
        <translation>继续</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>停止</translation>
    </message>
</context>
<context>
    <name>PlanPage</name>
    <message>
        <source>The sweep</source>
        <translation>扫描方案</translation>
    </message>
    <message>
        <source>The camera turns about the pan axis before a static board. Ask for an accuracy: the planner finds the shortest sweep that reaches it.</source>
        <translation>相机在静止的标定板前绕方位轴转动。给定所需精度，规划器会找出达到该精度的最短扫描。</translation>
    </message>
    <message>
        <source>Plan the sweep</source>
        <translation>规划扫描</translation>
    </message>
    <message>
        <source>optional: a saved image set with offset frames instead of the rig</source>
        <translation>可选：用含光心偏距帧的已保存图像集代替装置</translation>
    </message>
    <message>
        <source>Accuracy (mm, one sigma)</source>
        <translation>精度（mm，1σ）</translation>
    </message>
    <message>
        <source>Board</source>
        <translation>标定板</translation>
    </message>
    <message>
        <source>From (deg)</source>
        <translation>起始 (°)</translation>
    </message>
    <message>
        <source>To (deg)</source>
        <translation>终止 (°)</translation>
    </message>
    <message>
        <source>Step (deg)</source>
        <translation>步长 (°)</translation>
    </message>
    <message>
        <source>Or the images of</source>
        <translation>或使用图像集</translation>
    </message>
    <message>
        <source>Planned with the simulated camera&apos;s true intrinsics: calibration.yaml has none of the main camera yet.</source>
        <translation>按仿真相机的真实内参规划：calibration.yaml 中还没有主相机的内参。</translation>
    </message>
    <message>
        <source>The planner needs the main camera&apos;s intrinsics: calibrate them first (Camera intrinsics).</source>
        <translation>规划器需要主相机的内参：请先标定内参（相机内参）。</translation>
    </message>
    <message>
        <source>Planning…</source>
        <translation>正在规划…</translation>
    </message>
    <message>
        <source>The sweep turns pan at tilt 0 and the tilt reads {tilt_deg:.2f}°: turn it to 0 (Rig, Home the turntable), then plan again.</source>
        <translation>扫描在俯仰为 0 时转动方位轴，而俯仰读数为 {tilt_deg:.2f}°：请将其转到 0（装置，转台回零），然后重新规划。</translation>
    </message>
    <message>
        <source>The main camera does not see the whole board at pan {pan_deg:.2f}°: turn the turntable or move the board until it does, then plan again.</source>
        <translation>在方位 {pan_deg:.2f}° 处主相机看不到完整的标定板：请转动转台或移动标定板直到能看到，然后重新规划。</translation>
    </message>
    <message>
        <source>The board as the camera sees it now.</source>
        <translation>按相机当前看到的标定板规划。</translation>
    </message>
    <message>
        <source>The camera does not see the whole board in any sweep the planner tries: check the board and its distance.</source>
        <translation>在规划器尝试的任何扫描中，相机都看不到完整的标定板：请检查标定板及其距离。</translation>
    </message>
    <message>
        <source>No sweep reaches {accuracy_mm:g} mm; the best is ±{range_deg:g}° about pan {centre_deg:.2f}° in {step_deg:g}° steps ({std_mm:.3f} mm).</source>
        <translation>没有扫描能达到 {accuracy_mm:g} mm；最佳为以方位 {centre_deg:.2f}° 为中心 ±{range_deg:g}°、步长 {step_deg:g}°（{std_mm:.3f} mm）。</translation>
    </message>
    <message>
        <source>±{range_deg:g}° about pan {centre_deg:.2f}° in {step_deg:g}° steps: {frames} frames, {std_mm:.3f} mm expected (one sigma).</source>
        <translation>以方位 {centre_deg:.2f}° 为中心 ±{range_deg:g}°，步长 {step_deg:g}°：{frames} 帧，预计 {std_mm:.3f} mm（1σ）。</translation>
    </message>
</context>
<context>
    <name>PositionsPage</name>
    <message>
        <source>Positions</source>
        <translation>点位</translation>
    </message>
    <message>
        <source>position</source>
        <translation>点位</translation>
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
        <source>± (mm)</source>
        <translation>± (mm)</translation>
    </message>
    <message>
        <source>frames</source>
        <translation>帧数</translation>
    </message>
    <message>
        <source>Compare with reference distances…</source>
        <translation>与参考距离比较…</translation>
    </message>
    <message>
        <source>from</source>
        <translation>起点</translation>
    </message>
    <message>
        <source>to</source>
        <translation>终点</translation>
    </message>
    <message>
        <source>reference (mm)</source>
        <translation>参考值 (mm)</translation>
    </message>
    <message>
        <source>measured (mm)</source>
        <translation>测量值 (mm)</translation>
    </message>
    <message>
        <source>error (mm)</source>
        <translation>误差 (mm)</translation>
    </message>
    <message>
        <source>localization: {count} position(s)</source>
        <translation>定位：{count} 个位置</translation>
    </message>
    <message>
        <source>Reference distances</source>
        <translation>参考距离</translation>
    </message>
    <message>
        <source>CSV (*.csv)</source>
        <translation>CSV 文件 (*.csv)</translation>
    </message>
    <message>
        <source>z (mm), forward</source>
        <translation>z (mm)，前方</translation>
    </message>
    <message>
        <source>positions</source>
        <translation>点位</translation>
    </message>
    <message>
        <source>main camera</source>
        <translation>主相机</translation>
    </message>
    <message>
        <source>pan axis</source>
        <translation>方位轴</translation>
    </message>
    <message>
        <source>tilt axis</source>
        <translation>俯仰轴</translation>
    </message>
    <message>
        <source>No OpenGL on this display: the positions are shown from above (x, z) instead of in 3D.</source>
        <translation>此显示环境不支持 OpenGL：点位以俯视图 (x, z) 显示，而非三维视图。</translation>
    </message>
</context>
<context>
    <name>Progress</name>
    <message>
        <source>detecting</source>
        <translation>检测</translation>
    </message>
    <message>
        <source>detecting targets</source>
        <translation>检测靶标</translation>
    </message>
    <message>
        <source>detecting the targets</source>
        <translation>检测靶标</translation>
    </message>
    <message>
        <source>detecting the offset board</source>
        <translation>检测偏距标定板</translation>
    </message>
    <message>
        <source>detecting the rig&apos;s boards</source>
        <translation>检测相机组的标定板</translation>
    </message>
    <message>
        <source>detecting the turntable&apos;s board</source>
        <translation>检测转台上的标定板</translation>
    </message>
    <message>
        <source>rendering</source>
        <translation>渲染</translation>
    </message>
    <message>
        <source>acquiring</source>
        <translation>采集</translation>
    </message>
    <message>
        <source>planning</source>
        <translation>规划</translation>
    </message>
    <message>
        <source>turning</source>
        <translation>转动</translation>
    </message>
    <message>
        <source>measuring the offset</source>
        <translation>测量光心偏距</translation>
    </message>
    <message>
        <source>fitting the rig</source>
        <translation>拟合相机组</translation>
    </message>
    <message>
        <source>fitting the axes</source>
        <translation>拟合转轴</translation>
    </message>
    <message>
        <source>fitting the axis</source>
        <translation>拟合方位轴</translation>
    </message>
    <message>
        <source>the joint adjustment</source>
        <translation>联合平差</translation>
    </message>
    <message>
        <source>locating</source>
        <translation>定位</translation>
    </message>
    <message>
        <source>calibrating {camera}</source>
        <translation>标定 {camera}</translation>
    </message>
    <message>
        <source>{stage}: {done} of {total}</source>
        <translation>{stage}：{done} / {total}</translation>
    </message>
    <message>
        <source>step {number} of {count} · {stage}: {done} of {total}</source>
        <translation>第 {number} 步，共 {count} 步 · {stage}：{done} / {total}</translation>
    </message>
</context>
<context>
    <name>ResultPage</name>
    <message>
        <source>Result</source>
        <translation>结果</translation>
    </message>
    <message>
        <source>camera x (mm), stage axis {axis}</source>
        <translation>相机 x (mm)，位移台轴 {axis}</translation>
    </message>
    <message>
        <source>camera x (mm)</source>
        <translation>相机 x (mm)</translation>
    </message>
    <message>
        <source>camera z (mm), stage axis {axis}</source>
        <translation>相机 z (mm)，位移台轴 {axis}</translation>
    </message>
    <message>
        <source>camera z (mm)</source>
        <translation>相机 z (mm)</translation>
    </message>
    <message>
        <source>Align with the stage</source>
        <translation>用位移台对准</translation>
    </message>
    <message>
        <source>Verify</source>
        <translation>验证</translation>
    </message>
    <message>
        <source>After moving the camera: a new sweep, and the distance measured again</source>
        <translation>移动相机之后：重新扫描，再次测量距离</translation>
    </message>
    <message>
        <source>step</source>
        <translation>步</translation>
    </message>
    <message>
        <source>distance from the pan axis (mm)</source>
        <translation>距方位轴的距离 (mm)</translation>
    </message>
    <message>
        <source>Tolerance (mm)</source>
        <translation>容差 (mm)</translation>
    </message>
    <message>
        <source>optical centre</source>
        <translation>光心</translation>
    </message>
    <message>
        <source>pan axis</source>
        <translation>方位轴</translation>
    </message>
    <message>
        <source>{file} has no intrinsics of the main camera: calibrate them first (Camera intrinsics).</source>
        <translation>{file} 中没有主相机的内参：请先标定（相机内参）。</translation>
    </message>
    <message>
        <source>The optical centre is {distance} from the pan axis, at azimuth {azimuth}. Move the camera by x {x_mm:+.3f}, y {y_mm:+.3f}, z {z_mm:+.3f} mm (its own axes) to put it on the axis.</source>
        <translation>光心距方位轴 {distance}，方位角 {azimuth}。将相机沿其自身坐标轴移动 x {x_mm:+.3f}、y {y_mm:+.3f}、z {z_mm:+.3f} mm，即可使光心位于轴上。</translation>
    </message>
    <message>
        <source>along x: {move_mm:+.3f} mm</source>
        <translation>沿 x：{move_mm:+.3f} mm</translation>
    </message>
    <message>
        <source>along z: {move_mm:+.3f} mm</source>
        <translation>沿 z：{move_mm:+.3f} mm</translation>
    </message>
    <message>
        <source>&lt;b&gt;The optical centre is on the pan axis&lt;/b&gt; (within the tolerance): nothing to move.</source>
        <translation>&lt;b&gt;光心已位于方位轴上&lt;/b&gt;（在容差之内）：无需移动。</translation>
    </message>
    <message>
        <source>&lt;b&gt;Move the camera on its manual stage&lt;/b&gt; (directions as the camera looks at the board):&lt;ol&gt;&lt;li&gt;{along_x}&lt;/li&gt;&lt;li&gt;{along_z}&lt;/li&gt;&lt;li&gt;Press &lt;b&gt;Verify&lt;/b&gt;: the turntable sweeps again and the distance is measured anew.&lt;/li&gt;&lt;/ol&gt;</source>
        <translation>&lt;b&gt;在手动位移台上移动相机&lt;/b&gt;（方向以相机朝向标定板时为准）：&lt;ol&gt;&lt;li&gt;{along_x}&lt;/li&gt;&lt;li&gt;{along_z}&lt;/li&gt;&lt;li&gt;点击&lt;b&gt;验证&lt;/b&gt;：转台重新扫描，并再次测量距离。&lt;/li&gt;&lt;/ol&gt;</translation>
    </message>
    <message>
        <source>Along its x axis: no move.</source>
        <translation>沿相机 x 轴：无需移动。</translation>
    </message>
    <message>
        <source>Along its x axis: {distance_mm:.3f} mm to the right (+x).</source>
        <translation>沿相机 x 轴：向右移动 {distance_mm:.3f} mm (+x)。</translation>
    </message>
    <message>
        <source>Along its x axis: {distance_mm:.3f} mm to the left (−x).</source>
        <translation>沿相机 x 轴：向左移动 {distance_mm:.3f} mm (−x)。</translation>
    </message>
    <message>
        <source>Along its z axis (the optical axis): no move.</source>
        <translation>沿相机 z 轴（光轴）：无需移动。</translation>
    </message>
    <message>
        <source>Along its z axis (the optical axis): {distance_mm:.3f} mm forward, towards the board (+z).</source>
        <translation>沿相机 z 轴（光轴）：向前移动 {distance_mm:.3f} mm，靠近标定板 (+z)。</translation>
    </message>
    <message>
        <source>Along its z axis (the optical axis): {distance_mm:.3f} mm backward, away from the board (−z).</source>
        <translation>沿相机 z 轴（光轴）：向后移动 {distance_mm:.3f} mm，远离标定板 (−z)。</translation>
    </message>
    <message>
        <source>tolerance {tolerance_mm:.3f} mm</source>
        <translation>容差 {tolerance_mm:.3f} mm</translation>
    </message>
    <message>
        <source>distance ± 1σ</source>
        <translation>距离 ± 1σ</translation>
    </message>
    <message>
        <source>step {step}: {distance_mm:.3f} ± {std_mm:.3f} mm from the axis</source>
        <translation>第 {step} 步：距方位轴 {distance_mm:.3f} ± {std_mm:.3f} mm</translation>
    </message>
    <message>
        <source>the stage has no axis along the camera&apos;s {axes}: move it by hand ({moves})</source>
        <translation>位移台没有沿相机 {axes} 方向的轴：请手动移动（{moves}）</translation>
    </message>
    <message>
        <source>Aligned: {distance_mm:.3f} mm from the axis</source>
        <translation>已对准：距方位轴 {distance_mm:.3f} mm</translation>
    </message>
    <message>
        <source>Not aligned: {distance_mm:.3f} mm from the axis</source>
        <translation>未对准：距方位轴 {distance_mm:.3f} mm</translation>
    </message>
    <message>
        <source>alignment: {distance_mm:.3f} mm after {moves} moves</source>
        <translation>对准：移动 {moves} 次后距方位轴 {distance_mm:.3f} mm</translation>
    </message>
    <message>
        <source>calibration.yaml no longer holds the main camera&apos;s intrinsics and offset</source>
        <translation>calibration.yaml 中已不再有主相机的内参和光心偏距</translation>
    </message>
    <message>
        <source>alignment: the offset where it left the camera is not written: {reason}</source>
        <translation>对准：相机停留位置处的光心偏距未写入：{reason}</translation>
    </message>
    <message>
        <source>alignment: the move is not recorded: {reason}</source>
        <translation>对准：未记录此次移动：{reason}</translation>
    </message>
    <message>
        <source>The main camera has moved: the registration, the axes and the offset in calibration.yaml are of its old place and now marked stale; take the axes again before localizing.</source>
        <translation>主相机已移动：calibration.yaml 中的配准、转轴和光心偏距属于其原位置，现已标记为失效；定位前请重新标定转轴。</translation>
    </message>
    <message>
        <source>alignment: {sentence}</source>
        <translation>对准：{sentence}</translation>
    </message>
    <message>
        <source>Verifying: a new sweep…</source>
        <translation>正在验证：重新扫描…</translation>
    </message>
    <message>
        <source>check {number}: {distance_mm:.3f} ± {std_mm:.3f} mm from the axis</source>
        <translation>第 {number} 次验证：距方位轴 {distance_mm:.3f} ± {std_mm:.3f} mm</translation>
    </message>
    <message>
        <source>alignment: check {number}, {distance_mm:.3f} mm from the axis</source>
        <translation>对准：第 {number} 次验证，距方位轴 {distance_mm:.3f} mm</translation>
    </message>
</context>
<context>
    <name>Results</name>
    <message>
        <source>Results that will be stale</source>
        <translation>将失效的结果</translation>
    </message>
    <message>
        <source>This marks stale in calibration.yaml:
{sections}

They will have to be taken again. Go on?</source>
        <translation>这会在 calibration.yaml 中将以下结果标记为已失效：
{sections}

它们需要重新获取。继续吗？</translation>
    </message>
    <message>
        <source>Not written: {reason}</source>
        <translation>未写入：{reason}</translation>
    </message>
    <message>
        <source>{step}: not written: {reason}</source>
        <translation>{step}：未写入：{reason}</translation>
    </message>
    <message>
        <source>Written to {file}</source>
        <translation>已写入 {file}</translation>
    </message>
    <message>
        <source>{step}: wrote {file}</source>
        <translation>{step}：已写入 {file}</translation>
    </message>
    <message>
        <source>intrinsics</source>
        <translation>内参</translation>
    </message>
    <message>
        <source>axes</source>
        <translation>转轴</translation>
    </message>
    <message>
        <source>offset</source>
        <translation>光心偏距</translation>
    </message>
    <message>
        <source>localization</source>
        <translation>定位</translation>
    </message>
    <message>
        <source>{what} cannot be used: stale since {since} ({because}). Take them again with the wizard {wizard}.</source>
        <translation>{what}不能使用：自 {since} 起已失效（{because}）。请用向导“{wizard}”重新标定。</translation>
    </message>
    <message>
        <source>{what} cannot be used: stale since {since} ({because}). Take them again with the wizard {wizard}, or tick “{box}” to use them anyway.</source>
        <translation>{what}不能使用：自 {since} 起已失效（{because}）。请用向导“{wizard}”重新标定，或勾选“{box}”以仍然使用它们。</translation>
    </message>
</context>
<context>
    <name>ResultsPage</name>
    <message>
        <source>The rig and the axes</source>
        <translation>相机组与转轴</translation>
    </message>
    <message>
        <source>The board was not found in {missed} of the {images} images (a camera that did not see all of it); they were left out.</source>
        <translation>在 {images} 幅图像中有 {missed} 幅未找到标定板（相机未看到完整的标定板）；这些图像已被剔除。</translation>
    </message>
    <message>
        <source>Pan axis ± {pan_deg} and ± {pan_mm}, tilt axis ± {tilt_deg} and ± {tilt_mm} (in {frame}). Tilt is {skew_deg} from perpendicular to pan and misses it by {miss_mm}. The board points lie {pan_rms_mm} and {tilt_rms_mm} from their circles; the turntable&apos;s readings err by {noise_deg} (one sigma). {left_out} frame(s) left out as disagreeing.</source>
        <translation>方位轴 ± {pan_deg}、± {pan_mm}，俯仰轴 ± {tilt_deg}、± {tilt_mm}（在 {frame} 坐标系中）。俯仰轴与方位轴的垂直度偏差为 {skew_deg}，异面距离为 {miss_mm}。标定板点到其圆的距离为 {pan_rms_mm} 和 {tilt_rms_mm}；转台读数误差为 {noise_deg}（一倍标准差）。{left_out} 帧因与其余帧不一致而被剔除。</translation>
    </message>
    <message>
        <source>axes: skew {skew_deg}, miss {miss_mm}</source>
        <translation>转轴：垂直度偏差 {skew_deg}，异面距离 {miss_mm}</translation>
    </message>
    <message>
        <source>board</source>
        <translation>标定板</translation>
    </message>
    <message>
        <source>x (mm), main camera at zero</source>
        <translation>x (mm)，以零位主相机为原点</translation>
    </message>
    <message>
        <source>z (mm), forward</source>
        <translation>z (mm)，前方</translation>
    </message>
    <message>
        <source>cameras</source>
        <translation>相机</translation>
    </message>
    <message>
        <source>tilt axis</source>
        <translation>俯仰轴</translation>
    </message>
    <message>
        <source>pan axis</source>
        <translation>方位轴</translation>
    </message>
    <message>
        <source>No OpenGL on this display: the rig is shown from above (x, z) instead of in 3D.</source>
        <translation>此显示环境不支持 OpenGL：装置以俯视图 (x, z) 显示，而非三维视图。</translation>
    </message>
    <message>
        <source>Results</source>
        <translation>结果</translation>
    </message>
    <message>
        <source>camera</source>
        <translation>相机</translation>
    </message>
    <message>
        <source>views</source>
        <translation>视图数</translation>
    </message>
    <message>
        <source>RMS</source>
        <translation>均方根误差</translation>
    </message>
    <message>
        <source>RMS error (px)</source>
        <translation>均方根误差 (px)</translation>
    </message>
    <message>
        <source>view</source>
        <translation>视图</translation>
    </message>
    <message>
        <source>Leave the ticked views out and calibrate again</source>
        <translation>剔除勾选的视图并重新标定</translation>
    </message>
    <message>
        <source>Undistorted</source>
        <translation>去畸变</translation>
    </message>
    <message>
        <source>Views (tick to leave out; red: rejected as outliers)</source>
        <translation>视图（勾选以剔除；红色：已作为离群值剔除）</translation>
    </message>
    <message>
        <source>intrinsics: {sentence}</source>
        <translation>内参：{sentence}</translation>
    </message>
    <message>
        <source>Per-view error of the first camera (red: rejected as outliers)</source>
        <translation>第一台相机各视图的误差（红色：已作为离群值剔除）</translation>
    </message>
    <message>
        <source> (from simulated images)</source>
        <translation>（来自仿真图像）</translation>
    </message>
    <message>
        <source>{image}  left out</source>
        <translation>{image}  已剔除</translation>
    </message>
    <message>
        <source>Calibrating again without {count} views…</source>
        <translation>剔除 {count} 幅视图后重新标定…</translation>
    </message>
</context>
<context>
    <name>RigView</name>
    <message>
        <source>grid: squares of {spacing_mm:g} mm</source>
        <translation>网格：每格 {spacing_mm:g} mm</translation>
    </message>
    <message>
        <source>main camera</source>
        <translation>主相机</translation>
    </message>
    <message>
        <source>auxiliary cameras</source>
        <translation>辅助相机</translation>
    </message>
    <message>
        <source>pan axis</source>
        <translation>方位轴</translation>
    </message>
    <message>
        <source>frame {frame}: X, Y, Z, {length_mm:g} mm, a dot every {tick_mm:g} mm</source>
        <translation>坐标系 {frame}：X、Y、Z，长 {length_mm:g} mm，每 {tick_mm:g} mm 一个点</translation>
    </message>
    <message>
        <source>tilt axis</source>
        <translation>俯仰轴</translation>
    </message>
    <message>
        <source>board&apos;s path about the pan axis</source>
        <translation>标定板绕方位轴的轨迹</translation>
    </message>
    <message>
        <source>board&apos;s path about the tilt axis</source>
        <translation>标定板绕俯仰轴的轨迹</translation>
    </message>
    <message>
        <source>board at zero readings</source>
        <translation>零读数时的标定板</translation>
    </message>
    <message>
        <source>positions</source>
        <translation>点位</translation>
    </message>
</context>
<context>
    <name>RigWizard</name>
    <message>
        <source>This wizard is still working. Stop the work and close it? What it has taken and written so far is kept.</source>
        <translation>此向导仍在工作。停止工作并关闭它吗？目前已拍摄和写入的内容都会保留。</translation>
    </message>
</context>
<context>
    <name>RunPage</name>
    <message>
        <source>Calibrating</source>
        <translation>正在标定</translation>
    </message>
    <message>
        <source>Detecting the target in every image, then Zhang&apos;s method with outlier rejection.</source>
        <translation>在每幅图像中检测靶标，然后用张正友标定法标定并剔除离群值。</translation>
    </message>
</context>
<context>
    <name>ScreenTargetDialog</name>
    <message>
        <source>Show a target on a screen</source>
        <translation>在屏幕上显示靶标</translation>
    </message>
    <message>
        <source>Chessboard</source>
        <translation>棋盘格</translation>
    </message>
    <message>
        <source>Circle grid</source>
        <translation>圆点阵列</translation>
    </message>
    <message>
        <source>Asymmetric circle grid</source>
        <translation>非对称圆点阵列</translation>
    </message>
    <message>
        <source>ChArUco</source>
        <translation>ChArUco</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>Show full screen</source>
        <translation>全屏显示</translation>
    </message>
    <message>
        <source>Copy</source>
        <translation>复制</translation>
    </message>
    <message>
        <source>Save…</source>
        <translation>保存…</translation>
    </message>
    <message>
        <source>Target</source>
        <translation>靶标</translation>
    </message>
    <message>
        <source>ArUco dictionary</source>
        <translation>ArUco 字典</translation>
    </message>
    <message>
        <source>Monitor</source>
        <translation>显示器</translation>
    </message>
    <message>
        <source>Pixel pitch</source>
        <translation>像素间距</translation>
    </message>
    <message>
        <source>Manifest entry</source>
        <translation>清单条目</translation>
    </message>
    <message>
        <source>For comparison: the LCD of the published calibration has {pitch} mm.</source>
        <translation>作为对照：已发表的标定所用 LCD 的像素间距为 {pitch} mm。</translation>
    </message>
    <message>
        <source>This screen reports no physical size: enter its pixel pitch (from the panel&apos;s data sheet, or its width in mm over its width in pixels).</source>
        <translation>此屏幕未报告物理尺寸：请输入其像素间距（见面板规格书，或以毫米宽度除以像素宽度）。</translation>
    </message>
    <message>
        <source>Prefilled from the size the screen reports ({width:.0f} × {height:.0f} mm), which is often wrong: measure the pattern on the screen with a ruler and correct the pitch.</source>
        <translation>已按屏幕报告的尺寸（{width:.0f} × {height:.0f} mm）预填，该尺寸常有误：请用直尺测量屏幕上的图案并修正像素间距。</translation>
    </message>
    <message>
        <source>Screen {number}</source>
        <translation>屏幕 {number}</translation>
    </message>
    <message>
        <source>{name} — {width} × {height} px</source>
        <translation>{name} — {width} × {height} px</translation>
    </message>
    <message>
        <source>Inner corners</source>
        <translation>内角点</translation>
    </message>
    <message>
        <source>Squares</source>
        <translation>方格</translation>
    </message>
    <message>
        <source>Dots</source>
        <translation>圆点</translation>
    </message>
    <message>
        <source>No screen is connected.</source>
        <translation>未连接屏幕。</translation>
    </message>
    <message>
        <source>Dots {px} px apart: {mm:g} mm.</source>
        <translation>圆点间距 {px} px：{mm:g} mm。</translation>
    </message>
    <message>
        <source>Squares of {px} px: {mm:g} mm.</source>
        <translation>方格边长 {px} px：{mm:g} mm。</translation>
    </message>
    <message>
        <source>Pattern {width:.1f} × {height:.1f} mm ({width_px} × {height_px} px) on a screen of {screen_w} × {screen_h} px.</source>
        <translation>图案 {width:.1f} × {height:.1f} mm（{width_px} × {height_px} px），屏幕 {screen_w} × {screen_h} px。</translation>
    </message>
    <message>
        <source># shown full screen on {name} ({width} × {height} px, pixel pitch {pitch:g} mm): spacing {px} px</source>
        <translation># 全屏显示于 {name}（{width} × {height} px，像素间距 {pitch:g} mm）：间距 {px} px</translation>
    </message>
    <message>
        <source>The entry is on the clipboard.</source>
        <translation>条目已复制到剪贴板。</translation>
    </message>
    <message>
        <source>Save the target entry</source>
        <translation>保存靶标条目</translation>
    </message>
    <message>
        <source>YAML files (*.yaml *.yml)</source>
        <translation>YAML 文件 (*.yaml *.yml)</translation>
    </message>
    <message>
        <source>Written to {path}.</source>
        <translation>已写入 {path}。</translation>
    </message>
</context>
<context>
    <name>SourcePage</name>
    <message>
        <source>The images</source>
        <translation>图像</translation>
    </message>
    <message>
        <source>Seed 001&apos;s procedure: rig and register shots, pan and tilt sweeps of the board on the turntable, seen by the auxiliary cameras.</source>
        <translation>seed 001 的流程：相机组拍摄与配准拍摄，以及辅助相机观察下转台上标定板的方位扫描和俯仰扫描。</translation>
    </message>
    <message>
        <source>Take them on the simulated rig (about 200 images, a minute)</source>
        <translation>在仿真装置上拍摄（约 200 幅图像，约一分钟）</translation>
    </message>
    <message>
        <source>A saved image set:</source>
        <translation>已保存的图像集：</translation>
    </message>
    <message>
        <source>imageset.yaml or the folder holding it</source>
        <translation>imageset.yaml 或其所在文件夹</translation>
    </message>
    <message>
        <source>Board on the turntable (grid, spacing mm)</source>
        <translation>转台上的标定板（网格，间距 mm）</translation>
    </message>
    <message>
        <source>Plan the shots</source>
        <translation>规划拍摄</translation>
    </message>
    <message>
        <source>Predicts the σ of the axes before any image, from the joint adjustment and the calibration so far, and chooses the fewest shots that reach it</source>
        <translation>在拍摄任何图像之前，由联合平差和已有的标定预测各轴的 σ，并选出达到要求所需的最少拍摄</translation>
    </message>
    <message>
        <source>The axes&apos; directions to</source>
        <translation>各轴方向的要求</translation>
    </message>
    <message>
        <source>The plan was made for the other source: seed 001&apos;s shots again; plan again for this one.</source>
        <translation>该规划是为另一图像来源做的：已恢复 seed 001 的拍摄；请为当前来源重新规划。</translation>
    </message>
    <message>
        <source>Planning…</source>
        <translation>正在规划…</translation>
    </message>
    <message>
        <source>the tilt axis in aux1</source>
        <translation>aux1 中的俯仰轴</translation>
    </message>
    <message>
        <source>the pan axis in aux1</source>
        <translation>aux1 中的方位轴</translation>
    </message>
    <message>
        <source>the tilt axis</source>
        <translation>俯仰轴</translation>
    </message>
    <message>
        <source>the pan axis</source>
        <translation>方位轴</translation>
    </message>
    <message>
        <source>{file} has no intrinsics for {cameras}: calibrate each of them first with the camera intrinsics wizard, or take the whole procedure, intrinsics frames included, on the simulated rig (the first choice).</source>
        <translation>{file} 中没有 {cameras} 的内参：请先用相机内参向导逐一标定，或在仿真装置上完成包括内参帧在内的整个流程（第一个选项）。</translation>
    </message>
    <message>
        <source>{file} has no intrinsics for {cameras}: calibrate each of them first with the camera intrinsics wizard.</source>
        <translation>{file} 中没有 {cameras} 的内参：请先用相机内参向导逐一标定。</translation>
    </message>
    <message>
        <source>Take them on the rig&apos;s turntable (rig shots, register shots, sweeps)</source>
        <translation>在装置的转台上拍摄（相机组拍摄、配准拍摄、扫描）</translation>
    </message>
    <message>
        <source>Reference board of the register shots</source>
        <translation>配准拍摄的参考标定板</translation>
    </message>
    <message>
        <source>Before each register shot the reference board goes to another place, wholly in view of main and aux1, at another distance and tilt (on the simulated rig it moves itself): one shot leaves the axes in the main camera&apos;s frame several times less sure.</source>
        <translation>每次配准拍摄之前，参考标定板移到另一个位置：main 和 aux1 都能完整看到它，距离和倾角与之前不同（在模拟装置上它会自己移动）：只拍一次时，主相机坐标系中的转轴不确定度要大好几倍。</translation>
    </message>
    <message>
        <source>Register shots (the board moved between them)</source>
        <translation>配准拍摄次数（每次之间移动标定板）</translation>
    </message>
    <message>
        <source>No plan reaches {limit:g}° with these boards, cameras and noises: the most shots give {predicted:.4f}° ({figure}), limited most by {part} ({share:.0f} % of its variance).</source>
        <translation>在这些标定板、相机和噪声下，没有方案能达到 {limit:g}°：拍摄最多时为 {predicted:.4f}°（{figure}），主要受限于{part}（占其方差的 {share:.0f} %）。</translation>
    </message>
    <message>
        <source>Planned: rig shots every {rig:g}° of pan, {register} register places, the pan sweep every {pan:g}°, the tilt sweep every {tilt:g}°{views}. Predicted: the axes&apos; directions to {direction:.4f}° ({figure}; the calibration will write at most {at_most:.4f}°, 19 times in 20), their positions to {position:.3f} mm.</source>
        <translation>规划：每隔 {rig:g}° 方位角一次相机组拍摄，{register} 个配准位置，方位扫描每隔 {pan:g}°，俯仰扫描每隔 {tilt:g}°{views}。预测：各轴方向达到 {direction:.4f}°（{figure}；标定写出的值二十次中有十九次不超过 {at_most:.4f}°），其位置达到 {position:.3f} mm。</translation>
    </message>
    <message>
        <source>, {views} intrinsics views a camera{own}</source>
        <translation>，每台相机 {views} 幅内参视图{own}</translation>
    </message>
    <message>
        <source>The hardware configuration has no camera {cameras}: the axes procedure needs main and aux1 to aux4 (Rig, Hardware…).</source>
        <translation>硬件配置中没有相机 {cameras}：转轴标定流程需要 main 以及 aux1 至 aux4（装置，硬件…）。</translation>
    </message>
    <message>
        <source>The turntable has no tilt axis: the axes procedure sweeps pan and tilt (Rig, Hardware…).</source>
        <translation>转台没有俯仰轴：转轴标定流程需要进行方位扫描和俯仰扫描（装置，硬件…）。</translation>
    </message>
    <message>
        <source>Hold a board before one of the rig&apos;s cameras, or take an image set with intrinsics frames (imageset.yaml).</source>
        <translation>将标定板置于装置中某台相机前，或使用含内参帧的图像集（imageset.yaml）。</translation>
    </message>
    <message>
        <source>Live, from the camera</source>
        <translation>实时，来自相机</translation>
    </message>
    <message>
        <source>A saved image set</source>
        <translation>已保存的图像集</translation>
    </message>
    <message>
        <source>Camera</source>
        <translation>相机</translation>
    </message>
    <message>
        <source>Target (grid of inner corners or dots)</source>
        <translation>靶标（内角点或圆点的网格）</translation>
    </message>
    <message>
        <source>Browse…</source>
        <translation>浏览…</translation>
    </message>
    <message>
        <source>Render a set on the simulated rig</source>
        <translation>在仿真装置上渲染一组图像</translation>
    </message>
    <message>
        <source>Import intrinsics from a file…</source>
        <translation>从文件导入内参…</translation>
    </message>
    <message>
        <source>Intrinsics (and the rig, where the file has it) calibrated elsewhere: an OpenCV FileStorage, a ROS camera_info, a Kalibr camchain or a rotvis calibration. A file that names no camera gives the camera chosen above.</source>
        <translation>在别处标定的内参（文件中有相机组时也包括相机组）：OpenCV FileStorage、ROS camera_info、Kalibr camchain 或 rotvis 标定文件。未指明相机的文件用于上面所选的相机。</translation>
    </message>
    <message>
        <source>The lens distortion to calibrate. A Kalibr camchain takes k1, k2, p1, p2 only: choose the model without k3 for intrinsics to export to Kalibr.</source>
        <translation>要标定的镜头畸变。Kalibr camchain 只接受 k1、k2、p1、p2：若内参要导出到 Kalibr，请选择不含 k3 的模型。</translation>
    </message>
    <message>
        <source>Distortion model</source>
        <translation>畸变模型</translation>
    </message>
    <message>
        <source>The simulated operator holds the rig&apos;s chessboard.</source>
        <translation>仿真操作员手持装置的棋盘格标定板。</translation>
    </message>
    <message>
        <source>The image set&apos;s folder</source>
        <translation>图像集所在文件夹</translation>
    </message>
    <message>
        <source>The simulated rig is taking the images…</source>
        <translation>仿真装置正在拍摄图像…</translation>
    </message>
    <message>
        <source>{stage}: {done} of {total}</source>
        <translation>{stage}：{done} / {total}</translation>
    </message>
    <message>
        <source>Intrinsics calibrated elsewhere</source>
        <translation>在别处标定的内参</translation>
    </message>
    <message>
        <source>Calibrations (*.yaml *.yml *.xml *.json);;All files (*)</source>
        <translation>标定文件 (*.yaml *.yml *.xml *.json);;所有文件 (*)</translation>
    </message>
    <message>
        <source>Not imported: {reason}</source>
        <translation>未导入：{reason}</translation>
    </message>
    <message>
        <source>Not imported: calibration.yaml is left as it was.</source>
        <translation>未导入：calibration.yaml 保持原样。</translation>
    </message>
    <message>
        <source>Taken: {manifest} (simulated; every result from it says so).</source>
        <translation>已拍摄：{manifest}（仿真数据；由其得出的每个结果都会注明）。</translation>
    </message>
</context>
<context>
    <name>StopButton</name>
    <message>
        <source>not stopped: {reason}</source>
        <translation>未能停止：{reason}</translation>
    </message>
    <message>
        <source>every axis stopped by the operator; nothing moves until motion is allowed again</source>
        <translation>操作员已停止所有轴；在再次允许运动之前，任何轴都不会运动</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>停止</translation>
    </message>
    <message>
        <source>Halt every axis now and stop this step ({shortcut} anywhere); the frames taken are kept</source>
        <translation>立即停止所有轴并停止此步骤（任何地方按 {shortcut}）；已拍摄的帧均保留</translation>
    </message>
    <message>
        <source>Halt every axis now and stop this step ({shortcut} anywhere)</source>
        <translation>立即停住所有轴并停止此步骤（任何窗口中按 {shortcut}）</translation>
    </message>
</context>
<context>
    <name>TargetRow</name>
    <message>
        <source>spacing (mm)</source>
        <translation>间距 (mm)</translation>
    </message>
</context>
<context>
    <name>TargetWindow</name>
    <message>
        <source>rotvis target</source>
        <translation>rotvis 靶标</translation>
    </message>
</context>
<context>
    <name>Warnings</name>
    <message>
        <source>warning: {warning}</source>
        <translation>警告：{warning}</translation>
    </message>
    <message>
        <source>… and {count} more, in the log.</source>
        <translation>… 另有 {count} 条，见日志。</translation>
    </message>
</context>
<context>
    <name>Wizard</name>
    <message>
        <source>Export…</source>
        <translation>导出…</translation>
    </message>
</context>
<context>
    <name>Wizards</name>
    <message>
        <source>Camera intrinsics</source>
        <translation>相机内参</translation>
    </message>
    <message>
        <source>Auxiliary cameras and axes</source>
        <translation>辅助相机与转轴</translation>
    </message>
    <message>
        <source>Optical centre to pan axis</source>
        <translation>光心到方位轴的距离</translation>
    </message>
    <message>
        <source>Omnidirectional localization</source>
        <translation>全方位定位</translation>
    </message>
</context>
<context>
    <name>core</name>
    <message>
        <source>frame left out</source>
        <translation>该帧已剔除</translation>
    </message>
    <message>
        <source>{image}: the same image as {other}; counted once</source>
        <translation>{image}：与 {other} 是同一幅图像；只计一次</translation>
    </message>
    <message>
        <source>{image}: the image is {size} px, camera {camera}&apos;s intrinsics are for {expected} px; frame left out</source>
        <translation>{image}：图像为 {size} px，而相机 {camera} 的内参对应 {expected} px；该帧已剔除</translation>
    </message>
    <message>
        <source>{image}: {reason}; {missing}</source>
        <translation>{image}：{reason}；{missing}</translation>
    </message>
    <message>
        <source>{image}: {reason}</source>
        <translation>{image}：{reason}</translation>
    </message>
    <message>
        <source>camera {name}: {width}x{height}</source>
        <translation>相机 {name}：{width}x{height}</translation>
    </message>
    <message>
        <source>image size</source>
        <translation>图像尺寸</translation>
    </message>
    <message>
        <source>true {value} px</source>
        <translation>真值 {value} px</translation>
    </message>
    <message>
        <source>coverage: {fraction:.0%} of the image ({cols}x{rows} cells)</source>
        <translation>覆盖：图像的 {fraction:.0%}（{cols}x{rows} 个格）</translation>
    </message>
    <message>
        <source>{count} view(s) left out by the operator: {views}</source>
        <translation>操作员剔除了 {count} 个视图：{views}</translation>
    </message>
    <message>
        <source>{image}: rejected as an outlier ({rms_px:.3f} px RMS)</source>
        <translation>{image}：作为离群值剔除（RMS {rms_px:.3f} px）</translation>
    </message>
    <message>
        <source>RMS reprojection error</source>
        <translation>重投影误差 RMS</translation>
    </message>
    <message>
        <source>views used</source>
        <translation>使用的视图</translation>
    </message>
    <message>
        <source>views rejected as outliers</source>
        <translation>作为离群值剔除的视图</translation>
    </message>
    <message>
        <source>distortion model {model}; held fixed: {fixed}</source>
        <translation>畸变模型 {model}；固定：{fixed}</translation>
    </message>
    <message>
        <source>distortion model {model}</source>
        <translation>畸变模型 {model}</translation>
    </message>
    <message>
        <source>position {name}</source>
        <translation>点位 {name}</translation>
    </message>
    <message>
        <source>distance of the optical centre from the pan axis</source>
        <translation>光心到方位轴的距离</translation>
    </message>
    <message>
        <source>azimuth of the optical centre about the pan axis</source>
        <translation>光心绕方位轴的方位角</translation>
    </message>
    <message>
        <source>move of the optical centre onto the axis (the camera&apos;s axes)</source>
        <translation>使光心落到轴上的移动量（相机坐标轴）</translation>
    </message>
    <message>
        <source>move in the turntable&apos;s frame (dY, dZ)</source>
        <translation>转台坐标系中的移动量 (dY, dZ)</translation>
    </message>
    <message>
        <source>the readings&apos; noise (1σ)</source>
        <translation>读数噪声 (1σ)</translation>
    </message>
    <message>
        <source>hardware configuration</source>
        <translation>硬件配置</translation>
    </message>
    <message>
        <source>axes: name the controller&apos;s pan axis (and tilt, if it has one)</source>
        <translation>axes：请给出控制器的方位轴（如有俯仰轴，也请给出）</translation>
    </message>
    <message>
        <source>cameras: name at least one camera and its backend</source>
        <translation>cameras：请至少给出一台相机及其后端</translation>
    </message>
    <message>
        <source>needs a driver, a port and its axes</source>
        <translation>需要驱动、端口及其轴</translation>
    </message>
    <message>
        <source>axes: map {axes} to the controller&apos;s axis names</source>
        <translation>axes：请将 {axes} 对应到控制器的轴名</translation>
    </message>
    <message>
        <source>backend must be one of {backends}</source>
        <translation>backend 必须是 {backends} 之一</translation>
    </message>
    <message>
        <source>an opencv camera needs a source (device index, stream URL or video file)</source>
        <translation>opencv 相机需要一个来源（设备编号、视频流 URL 或视频文件）</translation>
    </message>
    <message>
        <source>sequence</source>
        <translation>采集序列</translation>
    </message>
    <message>
        <source>an angle is a number or {{from, to, step}} in degrees</source>
        <translation>角度是一个数，或以度为单位的 {{from, to, step}}</translation>
    </message>
    <message>
        <source>turntable: needs a driver (and a port, and its axes)</source>
        <translation>turntable：需要驱动（以及端口和轴）</translation>
    </message>
    <message>
        <source>turntable.axes: map pan (and tilt) to the controller&apos;s axes</source>
        <translation>turntable.axes：请将 pan（及 tilt）对应到控制器的轴</translation>
    </message>
    <message>
        <source>shots: the sequence takes no images</source>
        <translation>shots：该序列不拍摄任何图像</translation>
    </message>
    <message>
        <source>a mapping: stage, camera, target, pan_deg, tolerance_mm</source>
        <translation>应为映射：stage、camera、target、pan_deg、tolerance_mm</translation>
    </message>
    <message>
        <source>stage: a driver, its port, and axes from the camera&apos;s x, y, z to the stage&apos;s</source>
        <translation>stage：驱动、端口，以及从相机的 x、y、z 到位移台各轴的对应</translation>
    </message>
    <message>
        <source>camera {camera!r} is not among the cameras</source>
        <translation>相机 {camera!r} 不在 cameras 中</translation>
    </message>
    <message>
        <source>target {target!r} is not among the targets</source>
        <translation>靶标 {target!r} 不在 targets 中</translation>
    </message>
    <message>
        <source>the axes procedure turns pan and tilt: the turntable needs both axes (turntable.axes: pan, tilt)</source>
        <translation>转轴标定要转动方位和俯仰：转台需要两个轴（turntable.axes: pan, tilt）</translation>
    </message>
    <message>
        <source>the axes procedure needs the auxiliary cameras</source>
        <translation>转轴标定需要辅助相机</translation>
    </message>
    <message>
        <source>no angles for the {steps}</source>
        <translation>{steps} 没有角度</translation>
    </message>
    <message>
        <source> and {count} more</source>
        <translation>，另有 {count} 处</translation>
    </message>
    <message>
        <source>the sequence changed since this set was taken ({change}{more}): acquire into a new folder (the images taken stay as they are)</source>
        <translation>拍摄此图像集之后序列已改变（{change}{more}）：请采集到新文件夹（已拍摄的图像保持原样）</translation>
    </message>
    <message>
        <source>a shot is a mapping (role, target, cameras, pan_deg, ...)</source>
        <translation>一次拍摄是一个映射（role、target、cameras、pan_deg……）</translation>
    </message>
    <message>
        <source>role {role!r} is not one of {roles}</source>
        <translation>角色 {role!r} 不是 {roles} 之一</translation>
    </message>
    <message>
        <source>camera(s) {cameras} not among the cameras</source>
        <translation>相机 {cameras} 不在 cameras 中</translation>
    </message>
    <message>
        <source>a tilt angle, but the turntable has no tilt axis</source>
        <translation>给出了俯仰角，但转台没有俯仰轴</translation>
    </message>
    <message>
        <source>from &lt;= to and a positive step, please</source>
        <translation>请使 from &lt;= to，且步长为正</translation>
    </message>
    <message>
        <source>{count} angles from {start:g} to {stop:g} deg in steps of {step:g}: at most {most} (a larger step?)</source>
        <translation>从 {start:g} 到 {stop:g} 度、步长 {step:g}，共 {count} 个角度：最多 {most} 个（步长加大些？）</translation>
    </message>
    <message>
        <source>from, to and step must be numbers of degrees</source>
        <translation>from、to 和 step 必须是以度为单位的数</translation>
    </message>
    <message>
        <source>camera_matrix must be a 3x3 matrix with positive focal lengths</source>
        <translation>camera_matrix 必须是焦距为正的 3x3 矩阵</translation>
    </message>
    <message>
        <source>dist_coeffs must have 4, 5, 8, 12 or 14 numbers, not {count}</source>
        <translation>dist_coeffs 必须有 4、5、8、12 或 14 个数，而不是 {count} 个</translation>
    </message>
    <message>
        <source>image_size must be two positive whole numbers</source>
        <translation>image_size 必须是两个正整数</translation>
    </message>
    <message>
        <source>calibration file</source>
        <translation>标定文件</translation>
    </message>
    <message>
        <source>cameras have a pose_in_reference but there is no &apos;rig&apos; section</source>
        <translation>相机带有 pose_in_reference，但没有 &apos;rig&apos; 部分</translation>
    </message>
    <message>
        <source>&apos;cameras&apos; must map camera names to their results</source>
        <translation>&apos;cameras&apos; 必须将相机名映射到其结果</translation>
    </message>
    <message>
        <source>must be a mapping of keys to values</source>
        <translation>必须是键到值的映射</translation>
    </message>
    <message>
        <source>a camera entry holds intrinsics (camera_matrix, dist_coeffs, image_size) or a pose_in_reference</source>
        <translation>相机条目应包含内参（camera_matrix、dist_coeffs、image_size）或 pose_in_reference</translation>
    </message>
    <message>
        <source>&apos;{key}&apos; must be {expected}, not {value!r}</source>
        <translation>&apos;{key}&apos; 必须是{expected}，而不是 {value!r}</translation>
    </message>
    <message>
        <source>a number</source>
        <translation>数</translation>
    </message>
    <message>
        <source>a finite number</source>
        <translation>有限数</translation>
    </message>
    <message>
        <source>a whole number</source>
        <translation>整数</translation>
    </message>
    <message>
        <source>text</source>
        <translation>文本</translation>
    </message>
    <message>
        <source>true or false</source>
        <translation>true 或 false</translation>
    </message>
    <message>
        <source>a list of text</source>
        <translation>文本列表</translation>
    </message>
    <message>
        <source>a mapping of names to numbers</source>
        <translation>名称到数值的映射</translation>
    </message>
    <message>
        <source>a list</source>
        <translation>列表</translation>
    </message>
    <message>
        <source>&apos;{key}&apos; is missing</source>
        <translation>缺少 &apos;{key}&apos;</translation>
    </message>
    <message>
        <source>numbers</source>
        <translation>一组数</translation>
    </message>
    <message>
        <source>{count} numbers</source>
        <translation> {count} 个数</translation>
    </message>
    <message>
        <source>a {shape} matrix of numbers</source>
        <translation> {shape} 的数值矩阵</translation>
    </message>
    <message>
        <source>&apos;direction&apos; must be a non-zero vector</source>
        <translation>&apos;direction&apos; 必须是非零向量</translation>
    </message>
    <message>
        <source>{message} (it said: {said})</source>
        <translation>{message}（设备回复：{said}）</translation>
    </message>
    <message>
        <source>the folder to write into does not exist</source>
        <translation>要写入的文件夹不存在</translation>
    </message>
    <message>
        <source>not a rotvis {kind} (no &apos;{key}&apos; key)</source>
        <translation>不是 rotvis 的{kind}（没有 &apos;{key}&apos; 键）</translation>
    </message>
    <message>
        <source>&apos;{key}&apos; must be a positive integer, got {version!r}</source>
        <translation>&apos;{key}&apos; 必须是正整数，实为 {version!r}</translation>
    </message>
    <message>
        <source>written by a newer rotvis ({kind} schema {version}); this version reads up to {supported}: please upgrade</source>
        <translation>由更新版本的 rotvis 写入（{kind}格式版本 {version}）；本版本最多读取到 {supported}：请升级</translation>
    </message>
    <message>
        <source>file not found</source>
        <translation>找不到文件</translation>
    </message>
    <message>
        <source>{device}: stopped {where}</source>
        <translation>{device}：已停止 {where}</translation>
    </message>
    <message>
        <source>axis {axis} at {position:g} {unit}</source>
        <translation>轴 {axis} 停在 {position:g} {unit}</translation>
    </message>
    <message>
        <source>{device}: could not stop axis {axes} ({reason}); it may still be moving</source>
        <translation>{device}：无法停止轴 {axes}（{reason}）；它可能仍在运动</translation>
    </message>
    <message>
        <source>axis {axis}: {value:g} {unit} is past its limits ({low:g} to {high:g} {unit}); nothing moved</source>
        <translation>轴 {axis}：{value:g} {unit} 超出其限位（{low:g} 到 {high:g} {unit}）；未做任何移动</translation>
    </message>
    <message>
        <source>more than {most} shots in the sequence: days of acquisition (larger steps?)</source>
        <translation>序列中的拍摄超过 {most} 次：需要数天的采集（步长是否应更大？）</translation>
    </message>
    <message>
        <source>camera {camera}: its principal point ({cx:g}, {cy:g}) px is far outside its {width} × {height} px image</source>
        <translation>相机 {camera}：其主点（{cx:g}, {cy:g}）px 远在其 {width} × {height} px 图像之外</translation>
    </message>
    <message>
        <source>the intrinsics of camera {camera}</source>
        <translation>相机 {camera} 的内参</translation>
    </message>
    <message>
        <source>camera {camera}: its distortion ({coefficient}) turns back before the image&apos;s corners: they cannot be undistorted</source>
        <translation>相机 {camera}：其畸变（{coefficient}）在到达图像四角之前就折返：四角无法去畸变</translation>
    </message>
    <message>
        <source>camera {camera}: its distortion ({coefficient}) puts the image&apos;s corners {factor:.3g} times as far from the centre as the pinhole would: a lens&apos;s are within {least:g} to {most:g}</source>
        <translation>相机 {camera}：其畸变（{coefficient}）使图像四角离中心的距离为针孔模型的 {factor:.3g} 倍：真实镜头在 {least:g} 到 {most:g} 之间</translation>
    </message>
    <message>
        <source>&apos;matrix&apos; must be a symmetric covariance (finite, its diagonal not negative)</source>
        <translation>&apos;matrix&apos; 必须是对称的协方差矩阵（有限，对角线非负）</translation>
    </message>
    <message>
        <source>&apos;parameters&apos; names a parameter twice</source>
        <translation>&apos;parameters&apos; 中有参数重复出现</translation>
    </message>
    <message>
        <source>{section} (stale: {because})</source>
        <translation>{section}（已失效：{because}）</translation>
    </message>
    <message>
        <source>it was computed from {what}</source>
        <translation>它由{what}算出</translation>
    </message>
    <message>
        <source>the localized positions</source>
        <translation>定位的点位</translation>
    </message>
    <message>
        <source>&apos;xyz&apos; must be 3 finite numbers</source>
        <translation>&apos;xyz&apos; 必须是 3 个有限数</translation>
    </message>
    <message>
        <source>the optical centre&apos;s offset from the pan axis</source>
        <translation>光心相对方位轴的偏距</translation>
    </message>
    <message>
        <source>the main camera is not registered in the rig (no main_in_reference): the auxiliary cameras cannot be placed in the main camera&apos;s frame</source>
        <translation>主相机未在相机组中配准（没有 main_in_reference）：无法将辅助相机放入主相机坐标系</translation>
    </message>
    <message>
        <source>the calibration has no turntable axes (no turntable section): run the axes step first</source>
        <translation>标定中没有转台的轴（没有 turntable 部分）：请先运行转轴步骤</translation>
    </message>
    <message>
        <source>the turntable&apos;s axes are in frame {frame} and the main camera is not registered in it: they cannot be carried into the main camera&apos;s frame</source>
        <translation>转台的轴位于 {frame} 坐标系，而主相机未在其中配准：无法将其转换到主相机坐标系</translation>
    </message>
    <message>
        <source>camera {camera} has no pose in the rig of {reference} (cameras.{camera}.pose_in_reference)</source>
        <translation>相机 {camera} 在 {reference} 的相机组中没有位姿（cameras.{camera}.pose_in_reference）</translation>
    </message>
    <message>
        <source>&apos;state&apos; must be valid or stale, not {state!r}</source>
        <translation>&apos;state&apos; 必须是 valid 或 stale，而不是 {state!r}</translation>
    </message>
    <message>
        <source>its inputs changed</source>
        <translation>其输入已改变</translation>
    </message>
    <message>
        <source>the auxiliary cameras&apos; rig</source>
        <translation>辅助相机组</translation>
    </message>
    <message>
        <source>the main camera&apos;s registration</source>
        <translation>主相机的配准</translation>
    </message>
    <message>
        <source>the turntable&apos;s axes</source>
        <translation>转台的轴</translation>
    </message>
    <message>
        <source>empty file</source>
        <translation>空文件</translation>
    </message>
    <message>
        <source>truncated JPEG file (no end marker)</source>
        <translation>JPEG 文件不完整（没有结束标记）</translation>
    </message>
    <message>
        <source>truncated PNG file (no IEND chunk)</source>
        <translation>PNG 文件不完整（没有 IEND 块）</translation>
    </message>
    <message>
        <source>not an image file that OpenCV can decode</source>
        <translation>不是 OpenCV 能解码的图像文件</translation>
    </message>
    <message>
        <source>its cached detection {entry} does not match its checksum (edited or damaged): detected again</source>
        <translation>其缓存的检测结果 {entry} 与校验和不符（被编辑或已损坏）：已重新检测</translation>
    </message>
    <message>
        <source>the image is {width} × {height} px, larger than its camera&apos;s {largest_width} × {largest_height} px: not decoded</source>
        <translation>图像为 {width} × {height} px，大于其相机的 {largest_width} × {largest_height} px：未解码</translation>
    </message>
    <message>
        <source>the image is {width} × {height} px, more than the {most:.0f} megapixels rotvis decodes: not decoded</source>
        <translation>图像为 {width} × {height} px，超过 rotvis 解码的上限 {most:.0f} 百万像素：未解码</translation>
    </message>
    <message>
        <source>cannot read the file ({reason})</source>
        <translation>无法读取文件（{reason}）</translation>
    </message>
    <message>
        <source>no {size} {kind} grid found</source>
        <translation>未找到 {size} 的 {kind} 点阵</translation>
    </message>
    <message>
        <source>no {size} chessboard found</source>
        <translation>未找到 {size} 的棋盘格</translation>
    </message>
    <message>
        <source>charuco board: {markers} markers and {count} corners found, at least {least} corners needed</source>
        <translation>ChArUco 标定板：找到 {markers} 个标记和 {count} 个角点，至少需要 {least} 个角点</translation>
    </message>
    <message>
        <source>charuco board: the {count} corners found lie on one line</source>
        <translation>ChArUco 标定板：找到的 {count} 个角点位于一条直线上</translation>
    </message>
    <message>
        <source>points closer than 2 px ({spacing_px:.1f} px): the target is too small</source>
        <translation>点间距小于 2 px（{spacing_px:.1f} px）：靶标太小</translation>
    </message>
    <message>
        <source>no {size} chessboard found: the one in view shows {seen} inner corners (check the target&apos;s grid, or whether the board is whole in view)</source>
        <translation>未找到 {size} 的棋盘格：视野中的棋盘格有 {seen} 个内角点（请检查靶标的网格，或标定板是否完整在视野中）</translation>
    </message>
    <message>
        <source>the dots found touch their neighbours, as a chessboard&apos;s squares do: rejected</source>
        <translation>找到的圆点与相邻圆点相接，如同棋盘格的方格：已拒绝</translation>
    </message>
    <message>
        <source>the grid found is irregular (a point is off its row): rejected</source>
        <translation>找到的网格不规则（有点偏离所在行）：已拒绝</translation>
    </message>
    <message>
        <source>no {size} chessboard found: the corners along one edge of the grid found are where the board&apos;s border meets its squares; the board in view has {seen} inner corners (check the target&apos;s grid)</source>
        <translation>未找到 {size} 棋盘格：所找到网格一条边上的角点位于棋盘边框与方格相接之处；视野中的棋盘有 {seen} 个内角点（请检查标定板的网格）</translation>
    </message>
    <message>
        <source>{section}: stale since {since} ({because}); run the {step} step again, or give --allow-stale to use what is stale anyway</source>
        <translation>{section}：自 {since} 起已失效（{because}）；请重新运行 {step} 步骤，或给出 --allow-stale 以仍然使用已失效的结果</translation>
    </message>
    <message>
        <source>cannot be written ({reason})</source>
        <translation>无法写入（{reason}）</translation>
    </message>
    <message>
        <source>not valid YAML ({problem})</source>
        <translation>不是有效的 YAML（{problem}）</translation>
    </message>
    <message>
        <source>cannot write into this folder ({reason})</source>
        <translation>无法写入此文件夹（{reason}）</translation>
    </message>
    <message>
        <source>not a {kind}: it holds binary data, not text (an image?)</source>
        <translation>不是{kind}：其中是二进制数据而非文本（是图像吗？）</translation>
    </message>
    <message>
        <source>unknown format {format!r} (known: {formats})</source>
        <translation>未知格式 {format!r}（已知：{formats}）</translation>
    </message>
    <message>
        <source>the {format} format holds one camera: name it (or {all!r} for {formats})</source>
        <translation>{format} 格式只包含一台相机：请指定它（{formats} 可用 {all!r}）</translation>
    </message>
    <message>
        <source>the {format} format holds one camera: {all!r} is for {formats}</source>
        <translation>{format} 格式只包含一台相机：{all!r} 只用于 {formats}</translation>
    </message>
    <message>
        <source>holds no camera intrinsics</source>
        <translation>其中没有相机内参</translation>
    </message>
    <message>
        <source>is a file, not a folder to write the camera_info files into</source>
        <translation>这是一个文件，而不是用于写入 camera_info 文件的文件夹</translation>
    </message>
    <message>
        <source>holds no intrinsics of camera {camera} (it has: {cameras})</source>
        <translation>其中没有相机 {camera} 的内参（其中有：{cameras}）</translation>
    </message>
    <message>
        <source>OpenCV cannot write this file (use .yaml, .yml, .xml or .json)</source>
        <translation>OpenCV 无法写入此文件（请使用 .yaml、.yml、.xml 或 .json）</translation>
    </message>
    <message>
        <source>the {format} format holds the whole rig: it takes no camera (--camera is for {formats})</source>
        <translation>{format} 格式包含整个装置：不接受相机参数（--camera 用于 {formats}）</translation>
    </message>
    <message>
        <source>{format!r} is not a camera format (those are: {formats})</source>
        <translation>{format!r} 不是单相机格式（单相机格式有：{formats}）</translation>
    </message>
    <message>
        <source>ROS camera_info has no model with {count} distortion coefficients (thin-prism or tilt terms)</source>
        <translation>ROS camera_info 没有 {count} 个畸变系数的模型（薄棱镜或倾斜项）</translation>
    </message>
    <message>
        <source>none</source>
        <translation>无</translation>
    </message>
    <message>
        <source>not a calibration that rotvis reads (rotvis&apos;s calibration.yaml, an OpenCV FileStorage, a ROS camera_info or a Kalibr camchain)</source>
        <translation>不是 rotvis 能读取的标定（rotvis 的 calibration.yaml、OpenCV FileStorage、ROS camera_info 或 Kalibr camchain）</translation>
    </message>
    <message>
        <source>a fisheye model: rotvis has OpenCV&apos;s standard and rational models only</source>
        <translation>鱼眼模型：rotvis 只有 OpenCV 的标准模型和有理模型</translation>
    </message>
    <message>
        <source>the reference {reference!r} has no {key}</source>
        <translation>参考相机 {reference!r} 没有 {key}</translation>
    </message>
    <message>
        <source>must be a rotation (a 3 x 3 orthonormal matrix or a rotation vector)</source>
        <translation>必须是旋转（3 x 3 正交矩阵或旋转向量）</translation>
    </message>
    <message>
        <source>distortion model {model!r}: rotvis reads {models}</source>
        <translation>畸变模型 {model!r}：rotvis 只读取 {models}</translation>
    </message>
    <message>
        <source>{model} has {wanted} distortion coefficients, the file {count}</source>
        <translation>{model} 有 {wanted} 个畸变系数，而文件中有 {count} 个</translation>
    </message>
    <message>
        <source>an OpenCV file names no camera: give it as the intrinsics of one of the image set&apos;s cameras (cameras: NAME: intrinsics:)</source>
        <translation>OpenCV 文件没有指明相机：请把它作为图像集中某台相机的内参给出（cameras: NAME: intrinsics:）</translation>
    </message>
    <message>
        <source>OpenCV cannot read it as a FileStorage ({reason})</source>
        <translation>OpenCV 无法将其作为 FileStorage 读取（{reason}）</translation>
    </message>
    <message>
        <source>has no &apos;{key}&apos;</source>
        <translation>没有 &apos;{key}&apos;</translation>
    </message>
    <message>
        <source>&apos;{key}&apos; must be a matrix or numbers</source>
        <translation>&apos;{key}&apos; 必须是矩阵或一组数</translation>
    </message>
    <message>
        <source>&apos;{key}&apos; must be a text</source>
        <translation>&apos;{key}&apos; 必须是文本</translation>
    </message>
    <message>
        <source>&apos;{key}&apos; must be one number</source>
        <translation>&apos;{key}&apos; 必须是一个数</translation>
    </message>
    <message>
        <source>&apos;{key}&apos; must be three numbers (mm)</source>
        <translation>&apos;{key}&apos; 必须是三个数（mm）</translation>
    </message>
    <message>
        <source>must be a {rows} x {cols} matrix of {count} numbers</source>
        <translation>必须是 {count} 个数组成的 {rows} x {cols} 矩阵</translation>
    </message>
    <message>
        <source>must be a {rows} x {cols} matrix</source>
        <translation>必须是 {rows} x {cols} 矩阵</translation>
    </message>
    <message>
        <source>a second camera named {camera} (from its rostopic)</source>
        <translation>第二台名为 {camera} 的相机（由其 rostopic 得出）</translation>
    </message>
    <message>
        <source>{key} {value!r}: rotvis reads {wanted} only</source>
        <translation>{key} {value!r}：rotvis 只读取 {wanted}</translation>
    </message>
    <message>
        <source>the camera_info has no camera_name: give it as the intrinsics of one of the image set&apos;s cameras (cameras: NAME: intrinsics:)</source>
        <translation>camera_info 没有 camera_name：请把它作为图像集中某台相机的内参给出（cameras: NAME: intrinsics:）</translation>
    </message>
    <message>
        <source>the image set</source>
        <translation>该图像集</translation>
    </message>
    <message>
        <source>the rig</source>
        <translation>该装置</translation>
    </message>
    <message>
        <source>holds the intrinsics of camera(s) {cameras}, and none of the image set&apos;s ({set_cameras}): name its cameras as the set does</source>
        <translation>包含相机 {cameras} 的内参，但没有图像集中的任何相机（{set_cameras}）：请按图像集的命名来命名其相机</translation>
    </message>
    <message>
        <source>camera {camera}: {what} has no camera of that name (it has: {cameras})</source>
        <translation>相机 {camera}：{what}中没有这个名称的相机（其相机为：{cameras}）</translation>
    </message>
    <message>
        <source>image set</source>
        <translation>图像集</translation>
    </message>
    <message>
        <source> (and {count} more)</source>
        <translation>（另有 {count} 个）</translation>
    </message>
    <message>
        <source>&apos;targets&apos; must map target names to their descriptions</source>
        <translation>&apos;targets&apos; 必须将靶标名映射到其描述</translation>
    </message>
    <message>
        <source>&apos;cameras&apos; must map camera names to their entries</source>
        <translation>&apos;cameras&apos; 必须将相机名映射到其条目</translation>
    </message>
    <message>
        <source>&apos;frames&apos; must be a list</source>
        <translation>&apos;frames&apos; 必须是列表</translation>
    </message>
    <message>
        <source>&apos;calibration&apos; must be a file path</source>
        <translation>&apos;calibration&apos; 必须是文件路径</translation>
    </message>
    <message>
        <source>{name} is outside the set&apos;s folder{more}: rotvis reads only the set&apos;s own files (--allow-outside to read them anyway)</source>
        <translation>{name} 在图像集文件夹之外{more}：rotvis 只读取图像集自己的文件（仍要读取请用 --allow-outside）</translation>
    </message>
    <message>
        <source>a frame must be a mapping</source>
        <translation>一帧必须是映射</translation>
    </message>
    <message>
        <source>unknown key(s) {keys}</source>
        <translation>未知的键 {keys}</translation>
    </message>
    <message>
        <source>&apos;image&apos; must be a file path</source>
        <translation>&apos;image&apos; 必须是文件路径</translation>
    </message>
    <message>
        <source>unknown camera {name!r} (the set has: {cameras})</source>
        <translation>未知相机 {name!r}（图像集中有：{cameras}）</translation>
    </message>
    <message>
        <source>unknown target {name!r} (the set has: {targets})</source>
        <translation>未知靶标 {name!r}（图像集中有：{targets}）</translation>
    </message>
    <message>
        <source>unknown role {role!r} (known: {roles})</source>
        <translation>未知角色 {role!r}（已知：{roles}）</translation>
    </message>
    <message>
        <source>a camera entry must be a mapping</source>
        <translation>相机条目必须是映射</translation>
    </message>
    <message>
        <source>intrinsics must be a file path</source>
        <translation>intrinsics 必须是文件路径</translation>
    </message>
    <message>
        <source>{name!r} holds a NUL byte, which no file name can</source>
        <translation>{name!r} 含有 NUL 字节，任何文件名都不能含有它</translation>
    </message>
    <message>
        <source>{key} must be a finite number of degrees, got {value!r}</source>
        <translation>{key} 必须是以度为单位的有限数，实为 {value!r}</translation>
    </message>
    <message>
        <source>camera {camera}: Kalibr&apos;s radtan distortion has no {coefficient} (it is {value:.6g} here): radtan holds k1, k2, p1, p2 only; calibrate the camera&apos;s intrinsics with --model radtan (k3 held at 0) for a file Kalibr takes</source>
        <translation>相机 {camera}：Kalibr 的 radtan 畸变模型没有 {coefficient}（此处为 {value:.6g}）：radtan 只有 k1、k2、p1、p2；要得到 Kalibr 可用的文件，请用 --model radtan（k3 固定为 0）标定该相机的内参</translation>
    </message>
    <message>
        <source>a Kalibr camchain starts with the main camera, and the calibration has no intrinsics of it</source>
        <translation>Kalibr camchain 以主相机开头，而标定中没有它的内参</translation>
    </message>
    <message>
        <source>the calibration holds no camera intrinsics</source>
        <translation>标定中没有相机内参</translation>
    </message>
    <message>
        <source>the sheet would be {width:.0f} x {height:.0f} mm: rotvis draws targets on pages up to {page} ({most_w:g} x {most_h:g} mm, either way round); choose a smaller grid, spacing or margin</source>
        <translation>图纸将为 {width:.0f} x {height:.0f} mm：rotvis 绘制标定板的页面最大为 {page}（{most_w:g} x {most_h:g} mm，横竖均可）；请选择更小的网格、间距或页边距</translation>
    </message>
    <message>
        <source>the screen needs a positive size and pixel pitch, got {size} px at {pitch_mm} mm</source>
        <translation>屏幕需要正的尺寸和像素间距，实为 {size} px、{pitch_mm} mm</translation>
    </message>
    <message>
        <source>a dot spacing</source>
        <translation>圆点间距</translation>
    </message>
    <message>
        <source>squares</source>
        <translation>方格</translation>
    </message>
    <message>
        <source>a {grid} {kind} does not fit on a {size} px screen: it would get {square} of {spacing} px, and detection needs at least {least} px; choose a smaller grid or a larger screen</source>
        <translation>{grid} 的 {kind} 放不进 {size} px 的屏幕：其{square}只有 {spacing} px，而检测至少需要 {least} px；请选更小的网格或更大的屏幕</translation>
    </message>
    <message>
        <source>the {dictionary} markers would be {marker_px} px, under 2 px for each of their {cells} cells; choose a smaller grid or a dictionary of fewer bits</source>
        <translation>{dictionary} 标记将只有 {marker_px} px，其 {cells} 个单元每个不足 2 px；请选更小的网格或位数更少的字典</translation>
    </message>
    <message>
        <source>the reference file needs the columns {columns} (missing: {missing})</source>
        <translation>参考文件需要列 {columns}（缺少：{missing}）</translation>
    </message>
    <message>
        <source>the reference file has no distances</source>
        <translation>参考文件中没有距离</translation>
    </message>
    <message>
        <source>position(s) {positions} of the reference file were never measured (measured: {measured})</source>
        <translation>参考文件中的点位 {positions} 从未测量过（已测量：{measured}）</translation>
    </message>
    <message>
        <source>position(s) {positions} have no covariance: they cannot be compared with an uncertainty</source>
        <translation>点位 {positions} 没有协方差：无法带不确定度进行比较</translation>
    </message>
    <message>
        <source>a row needs the names of both positions</source>
        <translation>每行需要两个点位的名称</translation>
    </message>
    <message>
        <source>{key} must be a positive number of millimetres, got {value!r}</source>
        <translation>{key} 必须是以毫米为单位的正数，实为 {value!r}</translation>
    </message>
    <message>
        <source>a target must be a mapping with type, grid and spacing_mm</source>
        <translation>靶标必须是包含 type、grid 和 spacing_mm 的映射</translation>
    </message>
    <message>
        <source>unknown target type {kind!r} (known: {kinds})</source>
        <translation>未知靶标类型 {kind!r}（已知：{kinds}）</translation>
    </message>
    <message>
        <source>grid must be two integers [columns, rows], got {grid!r}</source>
        <translation>grid 必须是两个整数 [列, 行]，实为 {grid!r}</translation>
    </message>
    <message>
        <source>grid {grid} is too small for a {kind} target</source>
        <translation>对 {kind} 靶标而言，网格 {grid} 太小</translation>
    </message>
    <message>
        <source>diameter_mm is too large: the dots would touch</source>
        <translation>diameter_mm 太大：圆点会相互接触</translation>
    </message>
    <message>
        <source>unknown ArUco dictionary {dictionary!r}</source>
        <translation>未知的 ArUco 字典 {dictionary!r}</translation>
    </message>
    <message>
        <source>marker_mm must be smaller than the square (spacing_mm)</source>
        <translation>marker_mm 必须小于方格（spacing_mm）</translation>
    </message>
    <message>
        <source>{dictionary} has too few markers for a {grid} board</source>
        <translation>{dictionary} 的标记数不够 {grid} 的标定板使用</translation>
    </message>
    <message>
        <source>pan</source>
        <translation>方位</translation>
    </message>
    <message>
        <source>tilt</source>
        <translation>俯仰</translation>
    </message>
    <message>
        <source>turntable axes ({method}, {frames} frames, RMS {rms} px), in {frame}</source>
        <translation>转轴（{method}，{frames} 帧，RMS {rms} px），在 {frame} 坐标系中</translation>
    </message>
    <message>
        <source>turntable axes ({method}), in {frame}</source>
        <translation>转轴（{method}），在 {frame} 坐标系中</translation>
    </message>
    <message>
        <source>off the truth by {angle}°</source>
        <translation>与真值相差 {angle}°</translation>
    </message>
    <message>
        <source>off the truth by {distance} mm</source>
        <translation>与真值相差 {distance} mm</translation>
    </message>
    <message>
        <source>tilt from perpendicular to pan</source>
        <translation>俯仰轴对方位轴的垂直度偏差</translation>
    </message>
    <message>
        <source>tilt misses pan by</source>
        <translation>俯仰轴与方位轴的异面距离</translation>
    </message>
    <message>
        <source>{axis} angle error (measured from the images minus the reading, over the {axis} sweep at {other} 0, {shots} shots): RMS {rms}°, largest {largest}° at {axis} {reading}°</source>
        <translation>{axis}角度误差（由图像测得的角度减去读数，{other}为 0 时的{axis}扫描，{shots} 次拍摄）：RMS {rms}°，最大 {largest}°，位于{axis} {reading}°</translation>
    </message>
    <message>
        <source>{count} frame(s) left out as disagreeing with the rest</source>
        <translation>{count} 帧因与其余帧不一致而被剔除</translation>
    </message>
    <message>
        <source>{axis}: direction</source>
        <translation>{axis}：方向</translation>
    </message>
    <message>
        <source>{axis}: point</source>
        <translation>{axis}：轴上一点</translation>
    </message>
    <message>
        <source>an axis frame needs pan_deg, tilt_deg and its shot: {image}</source>
        <translation>转轴帧需要 pan_deg、tilt_deg 及其拍摄编号：{image}</translation>
    </message>
    <message>
        <source>camera {camera} has no pose in {reference}: give rig shots or an earlier calibration (--calib)</source>
        <translation>相机 {camera} 在 {reference} 中没有位姿：请提供相机组拍摄或先前的标定（--calib）</translation>
    </message>
    <message>
        <source>{axis} axis in {frame} (circle fits)</source>
        <translation>{axis}轴，在 {frame} 坐标系中（圆拟合）</translation>
    </message>
    <message>
        <source>{axis} axis in {frame}</source>
        <translation>{axis}轴，在 {frame} 坐标系中</translation>
    </message>
    <message>
        <source>{axis} angle error over its sweep (RMS)</source>
        <translation>{axis}扫描中的角度误差 (RMS)</translation>
    </message>
    <message>
        <source>{axis}: direction&apos;s one-sigma</source>
        <translation>{axis}：方向的 1σ</translation>
    </message>
    <message>
        <source>{axis}: position&apos;s one-sigma</source>
        <translation>{axis}：位置的 1σ</translation>
    </message>
    <message>
        <source>{axis}: off its circles (RMS)</source>
        <translation>{axis}：偏离其圆的距离 (RMS)</translation>
    </message>
    <message>
        <source>{axis} readings calibrated: {start} to {end}°</source>
        <translation>{axis}读数已标定：{start} 至 {end}°</translation>
    </message>
    <message>
        <source>{axis} readings calibrated: all round</source>
        <translation>{axis}读数已标定：整周</translation>
    </message>
    <message>
        <source>the circle fits&apos; {axis} axis is {angle}° and {distance} mm from the {method}&apos;s</source>
        <translation>圆拟合得到的{axis}轴与{method}的结果相差 {angle}° 和 {distance} mm</translation>
    </message>
    <message>
        <source>the image set has no frames for any step this version runs ({steps})</source>
        <translation>图像集中没有本版本任何步骤（{steps}）所需的帧</translation>
    </message>
    <message>
        <source>{count} file(s) outside the set&apos;s folder were read, as allowed (--allow-outside): {files}</source>
        <translation>按允许（--allow-outside）读取了图像集文件夹之外的 {count} 个文件：{files}</translation>
    </message>
    <message>
        <source>frames of role(s) {roles} are not processed by this version</source>
        <translation>本版本不处理角色 {roles} 的帧</translation>
    </message>
    <message>
        <source>the image set has no frames for the {step} step (roles {roles})</source>
        <translation>图像集中没有 {step} 步骤所需的帧（角色 {roles}）</translation>
    </message>
    <message>
        <source>no intrinsics for camera {camera}: give intrinsics frames or an earlier calibration (--calib)</source>
        <translation>相机 {camera} 没有内参：请提供内参帧或先前的标定（--calib）</translation>
    </message>
    <message>
        <source>camera {camera}: its intrinsics are for {expected} px images, its images here are {size} px: intrinsics of another camera or resolution? (calibrate it on these images, or give its own with --calib)</source>
        <translation>相机 {camera}：其内参对应 {expected} px 的图像，而此处的图像为 {size} px：是其他相机或其他分辨率的内参吗？（请用这些图像标定，或用 --calib 给出它自己的内参）</translation>
    </message>
    <message>
        <source>{role} frames show several targets ({targets}): one board per role</source>
        <translation>{role} 帧中出现了多个靶标（{targets}）：每个角色只用一块标定板</translation>
    </message>
    <message>
        <source>the image set has no intrinsics frames for {cameras}</source>
        <translation>图像集中没有 {cameras} 的内参帧</translation>
    </message>
    <message>
        <source>the image set has no intrinsics frames</source>
        <translation>图像集中没有内参帧</translation>
    </message>
    <message>
        <source>the target {targets} was found in none of its {images} images: check the target&apos;s type and grid</source>
        <translation>在其 {images} 幅图像中均未找到靶标 {targets}：请检查靶标的类型和网格</translation>
    </message>
    <message>
        <source>no camera {name!r} in the image set (it has: {cameras})</source>
        <translation>图像集中没有相机 {name!r}（其中有：{cameras}）</translation>
    </message>
    <message>
        <source>{image} ({role}): the same image as the {other_role} frame {other}; counted once in the joint adjustment</source>
        <translation>{image}（{role}）：与 {other_role} 帧 {other} 是同一张图像；在联合平差中只计一次</translation>
    </message>
    <message>
        <source>the calibration has no turntable axes (a turntable section, or the offset step&apos;s pan axis): run the axes step first or give --calib</source>
        <translation>标定中没有转轴（转台部分，或光心偏距步骤的方位轴）：请先标定转轴或给出 --calib</translation>
    </message>
    <message>
        <source>positions in {frame} ({turntable} turntable)</source>
        <translation>{frame} 坐标系中的点位（{turntable} 转台）</translation>
    </message>
    <message>
        <source>positions in {frame}</source>
        <translation>{frame} 坐标系中的点位</translation>
    </message>
    <message>
        <source>localize frames come from several cameras ({cameras}): only the camera on the turntable locates</source>
        <translation>定位帧来自多台相机（{cameras}）：只有转台上的相机用于定位</translation>
    </message>
    <message>
        <source>the target was found in no localize frame</source>
        <translation>在所有定位帧中均未找到靶标</translation>
    </message>
    <message>
        <source>off the truth: mean {mean} mm, largest {largest} mm</source>
        <translation>与真值的偏差：平均 {mean} mm，最大 {largest} mm</translation>
    </message>
    <message>
        <source>circle-centre bias corrected: up to {bias_px} px ({shift_mm} mm)</source>
        <translation>已校正圆心偏差：最多 {bias_px} px（{shift_mm} mm）</translation>
    </message>
    <message>
        <source>the turntable&apos;s axes are in frame {frame}, not in the main camera&apos;s: register the main camera (register shots) so that they can be carried into it</source>
        <translation>转轴位于 {frame} 坐标系，而不在主相机坐标系中：请配准主相机（配准拍摄），以便将转轴转换到主相机坐标系</translation>
    </message>
    <message>
        <source>a localize frame needs its position and pan_deg: {image}</source>
        <translation>定位帧需要其点位和 pan_deg：{image}</translation>
    </message>
    <message>
        <source>a localize frame needs tilt_deg on a two-axis turntable: {image}</source>
        <translation>在双轴转台上，定位帧需要 tilt_deg：{image}</translation>
    </message>
    <message>
        <source>the calibration has the pan axis only, but the frame was taken at tilt {tilt:g} deg: {image}</source>
        <translation>标定中只有方位轴，但该帧拍摄于俯仰 {tilt:g} 度：{image}</translation>
    </message>
    <message>
        <source>position {name}: the target was found in none of its {count} frame(s); not located</source>
        <translation>点位 {name}：在其 {count} 帧中都未找到靶标；未定位</translation>
    </message>
    <message>
        <source>{image}: {axis} {reading:g} deg is outside the range the axes were calibrated over ({low:g} to {high:g} deg)</source>
        <translation>{image}：{axis} {reading:g} 度超出了转轴标定时的范围（{low:g} 到 {high:g} 度）</translation>
    </message>
    <message>
        <source>the sweep covers only {low:g} to {high:g} deg: the distance is uncertain to ±{std_mm:.2f} mm; {wider_low:g} to {wider_high:g} deg in steps of {step:g} would give ±{better_mm:.3f} mm if the board stays in view (rotvis plan offset)</source>
        <translation>扫描只覆盖 {low:g} 到 {high:g} 度：距离的不确定度为 ±{std_mm:.2f} mm；若标定板保持在视野中，以 {step:g} 度为步长从 {wider_low:g} 到 {wider_high:g} 度可达 ±{better_mm:.3f} mm（rotvis plan offset）</translation>
    </message>
    <message>
        <source>offset of camera {camera}</source>
        <translation>相机 {camera} 的光心偏距</translation>
    </message>
    <message>
        <source>the image set has no offset frames</source>
        <translation>图像集中没有光心偏距帧</translation>
    </message>
    <message>
        <source>offset frames come from several cameras ({cameras}): the procedure is for one camera</source>
        <translation>光心偏距帧来自多台相机（{cameras}）：该方法只针对一台相机</translation>
    </message>
    <message>
        <source>offset frames show several targets ({targets}): the board must stay the same</source>
        <translation>光心偏距帧中出现了多个靶标（{targets}）：标定板必须保持不变</translation>
    </message>
    <message>
        <source>two frames only: the joint fit needs three or more; the result is the coordinate-transformation method&apos;s, without an uncertainty</source>
        <translation>只有两帧：联合拟合需要三帧或更多；结果来自坐标变换法，没有不确定度</translation>
    </message>
    <message>
        <source>the closed form&apos;s assumption (the offset along the optical axis, the axis parallel to the camera&apos;s y axis) does not hold here: its model misses the second view by {residual_px:.2f} px, and its {distance_mm:.2f} mm is biased; it is not the result</source>
        <translation>闭式解的假设（偏距沿光轴、转轴平行于相机 y 轴）在此不成立：其模型与第二个视图相差 {residual_px:.2f} px，其 {distance_mm:.2f} mm 有偏差；不作为结果</translation>
    </message>
    <message>
        <source>pan axis in the camera&apos;s frame: direction {direction}, point {point} mm</source>
        <translation>相机坐标系中的方位轴：方向 {direction}，轴上一点 {point} mm</translation>
    </message>
    <message>
        <source>check after the move, {frames} frames: optical centres within x {x}, y {y}, z {z} mm (one sigma, PnP)</source>
        <translation>移动后的检验，{frames} 帧：光心在 x {x}、y {y}、z {z} mm 以内（1σ，PnP）</translation>
    </message>
    <message>
        <source>offset of camera {camera} ({method}, {frames} frames, {start} to {end}°)</source>
        <translation>相机 {camera} 的光心偏距（{method}，{frames} 帧，{start} 至 {end}°）</translation>
    </message>
    <message>
        <source>offset of camera {camera} ({method}, {frames} frames)</source>
        <translation>相机 {camera} 的光心偏距（{method}，{frames} 帧）</translation>
    </message>
    <message>
        <source>an offset frame needs the turntable&apos;s reading (pan_deg): {image}</source>
        <translation>光心偏距帧需要转台读数（pan_deg）：{image}</translation>
    </message>
    <message>
        <source>closed form (pairs of views a turn apart)</source>
        <translation>闭式解（相隔一次转动的视图对）</translation>
    </message>
    <message>
        <source>coordinate transformation</source>
        <translation>坐标变换</translation>
    </message>
    <message>
        <source>distance to the axis after the move</source>
        <translation>移动后到轴的距离</translation>
    </message>
    <message>
        <source>unknown step {name!r} (this version runs: {steps})</source>
        <translation>未知步骤 {name!r}（本版本可运行：{steps}）</translation>
    </message>
    <message>
        <source>rig, in {reference} ({shots} shots, RMS {rms} px)</source>
        <translation>相机组，在 {reference} 坐标系中（{shots} 次拍摄，RMS {rms} px）</translation>
    </message>
    <message>
        <source>rig, in {reference}</source>
        <translation>相机组，在 {reference} 坐标系中</translation>
    </message>
    <message>
        <source>main camera at pan = tilt = 0, in {reference}, from {shots} register shots</source>
        <translation>方位 = 俯仰 = 0 时的主相机，在 {reference} 坐标系中，来自 {shots} 次配准拍摄</translation>
    </message>
    <message>
        <source>main camera at pan = tilt = 0, in {reference}</source>
        <translation>方位 = 俯仰 = 0 时的主相机，在 {reference} 坐标系中</translation>
    </message>
    <message>
        <source>{camera} at t</source>
        <translation>{camera} 的平移 t</translation>
    </message>
    <message>
        <source>{camera}: rotation&apos;s one-sigma</source>
        <translation>{camera}：旋转的 1σ</translation>
    </message>
    <message>
        <source>{camera}: translation&apos;s one-sigma</source>
        <translation>{camera}：平移的 1σ</translation>
    </message>
    <message>
        <source>a {role} frame needs its shot number: {image}</source>
        <translation>{role} 帧需要其拍摄编号：{image}</translation>
    </message>
    <message>
        <source>no frame twice in a row: {reason}</source>
        <translation>连续两次没有帧：{reason}</translation>
    </message>
    <message>
        <source>a pylon camera needs its serial, user_name or ip</source>
        <translation>pylon 相机需要其序列号（serial）、用户定义名称（user_name）或 IP 地址（ip）</translation>
    </message>
    <message>
        <source>pixel_format must be one of {formats}</source>
        <translation>pixel_format 必须是 {formats} 之一</translation>
    </message>
    <message>
        <source>a genicam camera has no {keys} (it takes {known})</source>
        <translation>genicam 相机没有 {keys}（它接受 {known}）</translation>
    </message>
    <message>
        <source>trigger must be one of {triggers}, not {trigger!r}</source>
        <translation>trigger 必须是 {triggers} 之一，而不是 {trigger!r}</translation>
    </message>
    <message>
        <source>roi is [x, y, width, height] in pixels</source>
        <translation>roi 是以像素为单位的 [x, y, 宽, 高]</translation>
    </message>
    <message>
        <source>{key} is true or false</source>
        <translation>{key} 须为 true 或 false</translation>
    </message>
    <message>
        <source>name the camera by its serial or by its index, not both</source>
        <translation>请用序列号或序号指定相机，不要两者同时使用</translation>
    </message>
    <message>
        <source>{key} must not be empty</source>
        <translation>{key} 不能为空</translation>
    </message>
    <message>
        <source>Move the board {target!r} to its place {place} of {places}: wholly in view of {cameras}, at another distance and tilt than before, and leave it still</source>
        <translation>请把标定板 {target!r} 移到第 {place} 个位置（共 {places} 个）：让 {cameras} 都能完整看到它，距离和倾角与之前不同，然后保持不动</translation>
    </message>
    <message>
        <source>the axes procedure takes at least one register shot</source>
        <translation>转轴流程至少需要一次配准拍摄</translation>
    </message>
    <message>
        <source>{main} and {reference} do not both see the whole reference board at any of its places of the register shots: move the board until they do</source>
        <translation>在配准拍摄的任何一个位置上，{main} 和 {reference} 都不能同时完整看到参考标定板：请移动标定板，直到它们都能看到</translation>
    </message>
    <message>
        <source>shot {shot} takes the target {target!r} at its place {place}, and nobody is there to move it</source>
        <translation>第 {shot} 次拍摄要求标靶 {target!r} 位于第 {place} 个位置，但没有人可以移动它</translation>
    </message>
    <message>
        <source>{key} must be an integer, got {value!r}</source>
        <translation>{key} 必须是整数，得到的是 {value!r}</translation>
    </message>
    <message>
        <source>grid {grid} is too large: a target has at most {most} points a side</source>
        <translation>网格 {grid} 过大：标定板每边最多 {most} 个点</translation>
    </message>
    <message>
        <source>{count} more like these ({what}): {names}{more}</source>
        <translation>另有 {count} 条同类消息（{what}）：{names}{more}</translation>
    </message>
    <message>
        <source> of at most {high:g}</source>
        <translation>，至多 {high:g}</translation>
    </message>
    <message>
        <source> above {above:g} and at most {high:g}</source>
        <translation>，大于 {above:g} 且至多 {high:g}</translation>
    </message>
    <message>
        <source> above {above:g}</source>
        <translation>，大于 {above:g}</translation>
    </message>
    <message>
        <source> from {low:g} to {high:g}</source>
        <translation>，从 {low:g} 到 {high:g}</translation>
    </message>
    <message>
        <source> of {low:g} or more</source>
        <translation>，不小于 {low:g}</translation>
    </message>
    <message>
        <source>more than {most} angles from {start:g} to {stop:g} deg in steps of {step:g} (a larger step?)</source>
        <translation>从 {start:g} 到 {stop:g} deg、步长 {step:g} 超过 {most} 个角度（步长是否应更大？）</translation>
    </message>
    <message>
        <source>nothing</source>
        <translation>无</translation>
    </message>
    <message>
        <source>must be a whole number{range}, not {value}</source>
        <translation>必须是整数{range}，而不是 {value}</translation>
    </message>
    <message>
        <source>must be a finite number{range}, not {value}</source>
        <translation>必须是有限的数{range}，而不是 {value}</translation>
    </message>
    <message>
        <source>no intrinsics for camera {camera}: the earlier calibration has those of {cameras} only; give intrinsics frames of it, or an earlier calibration that has it (--calib)</source>
        <translation>没有相机 {camera} 的内参：先前的标定只有 {cameras} 的内参；请提供它的内参帧，或包含它的先前标定（--calib）</translation>
    </message>
    <message>
        <source>the {role} frames of camera {camera} ({frames}): every reading {axis}_deg disagrees with the turn the images show (by {gap:.1f} deg between two frames, as a rule): are they this sweep&apos;s readings?</source>
        <translation>相机 {camera} 的 {role} 帧（{frames}）：每个读数 {axis}_deg 都与图像显示的转动不符（两帧之间通常相差 {gap:.1f} deg）：它们是这次扫描的读数吗？</translation>
    </message>
    <message>
        <source>the {role} frames of camera {camera} ({frames}) all read {axis}_deg {value:g}, and their images show the board turning by up to {seen:.1f} deg: the readings are all one angle; give each frame the turntable&apos;s reading</source>
        <translation>相机 {camera} 的 {role} 帧（{frames}）的读数 {axis}_deg 都是 {value:g}，而其图像显示标定板转动了最多 {seen:.1f} deg：读数全是同一个角度；请为每帧给出转台的读数</translation>
    </message>
    <message>
        <source>the {role} frames of camera {camera} ({frames}): their images show the board turning {factor:.1f} times as far as their readings {axis}_deg say (180/pi is 57.3): the readings look like radians; give them in degrees</source>
        <translation>相机 {camera} 的 {role} 帧（{frames}）：其图像显示标定板转动的角度是读数 {axis}_deg 的 {factor:.1f} 倍（180/pi 为 57.3）：读数看来是弧度；请以度为单位给出</translation>
    </message>
    <message>
        <source>{count} of its frames are one image, counted once ({images})</source>
        <translation>其中 {count} 帧是同一张图像，只计一次（{images}）</translation>
    </message>
    <message>
        <source>{reason} ({count}: {images})</source>
        <translation>{reason}（{count} 个：{images}）</translation>
    </message>
    <message>
        <source>none of its {images} images could be read: {unread}</source>
        <translation>其 {images} 幅图像均无法读取：{unread}</translation>
    </message>
    <message>
        <source>{problem}; {count} could not be read: {unread}</source>
        <translation>{problem}；{count} 幅无法读取：{unread}</translation>
    </message>
    <message>
        <source>{problem}; {copies}</source>
        <translation>{problem}；{copies}</translation>
    </message>
    <message>
        <source>{camera}: RMS</source>
        <translation>{camera}：RMS</translation>
    </message>
    <message>
        <source>joint adjustment</source>
        <translation>联合平差</translation>
    </message>
    <message>
        <source>joint fit</source>
        <translation>联合拟合</translation>
    </message>
    <message>
        <source>as given</source>
        <translation>按给定值</translation>
    </message>
    <message>
        <source>{stale}; {simulated}</source>
        <translation>{stale}；{simulated}</translation>
    </message>
    <message>
        <source>stale since {since}: {because}</source>
        <translation>自 {since} 起失效：{because}</translation>
    </message>
    <message>
        <source>from simulated images (the digital twin)</source>
        <translation>来自仿真图像（数字孪生）</translation>
    </message>
    <message>
        <source>turntable readings</source>
        <translation>转台读数</translation>
    </message>
    <message>
        <source>rig shots</source>
        <translation>相机组拍摄</translation>
    </message>
    <message>
        <source>register shots</source>
        <translation>配准拍摄</translation>
    </message>
    <message>
        <source>pan sweep</source>
        <translation>方位扫描</translation>
    </message>
    <message>
        <source>tilt sweep</source>
        <translation>俯仰扫描</translation>
    </message>
    <message>
        <source>offset sweep</source>
        <translation>光心偏距扫描</translation>
    </message>
    <message>
        <source>sweep after the move</source>
        <translation>移动后的扫描</translation>
    </message>
    <message>
        <source>given {keys}</source>
        <translation>已给定的 {keys}</translation>
    </message>
    <message>
        <source>{camera}&apos;s intrinsics views</source>
        <translation>{camera} 的内参视图</translation>
    </message>
    <message>
        <source>{position}&apos;s frames</source>
        <translation>{position} 的帧</translation>
    </message>
    <message>
        <source>the joint adjustment needs the pan axis: no turntable or offset section to start it from</source>
        <translation>联合平差需要方位轴：没有可作为初值的转台或光心偏距部分</translation>
    </message>
    <message>
        <source>the joint adjustment needs the main camera&apos;s pose in aux1 (the registration)</source>
        <translation>联合平差需要主相机在 aux1 中的位姿（配准）</translation>
    </message>
    <message>
        <source>the joint adjustment needs camera {camera}&apos;s intrinsics</source>
        <translation>联合平差需要相机 {camera} 的内参</translation>
    </message>
    <message>
        <source>the turntable&apos;s axes are not known in {frame}: the joint adjustment cannot start from them</source>
        <translation>转台的轴在 {frame} 中未知：联合平差无法以其为初值</translation>
    </message>
    <message>
        <source>the joint adjustment needs camera {camera}&apos;s pose in aux1 (the rig)</source>
        <translation>联合平差需要相机 {camera} 在 aux1 中的位姿（相机组）</translation>
    </message>
    <message>
        <source>{count} corner(s) in {views} view(s) found less well than their view&apos;s others (glare, a code dot, blur?) are left out of the intrinsics fit, their views kept</source>
        <translation>{views} 幅视图中有 {count} 个角点的定位不如同一视图中的其他角点（眩光、编码点或模糊？），已从内参拟合中剔除，其视图仍保留</translation>
    </message>
    <message>
        <source>{views} usable view(s) with {points} points: the {model} model needs at least {needed} views and twice as many coordinates as unknowns</source>
        <translation>可用视图 {views} 个、点 {points} 个：{model} 模型至少需要 {needed} 个视图，且坐标数须为未知数的两倍以上</translation>
    </message>
    <message>
        <source>{image}: image size {size} differs from the camera&apos;s {expected}; view left out</source>
        <translation>{image}：图像尺寸 {size} 与相机的 {expected} 不同；该视图已剔除</translation>
    </message>
    <message>
        <source>camera(s) {cameras} share no shot with {reference} or a camera joined to it: the rig cannot be joined</source>
        <translation>相机 {cameras} 与 {reference} 或与其相连的相机没有共同的拍摄：无法连成相机组</translation>
    </message>
    <message>
        <source>the reference camera {reference} is in no rig shot</source>
        <translation>参考相机 {reference} 不在任何相机组拍摄中</translation>
    </message>
    <message>
        <source>no register shot shows the board to {camera} and a placed camera at the same time</source>
        <translation>没有一次配准拍摄能让 {camera} 和一台已定位的相机同时看到标定板</translation>
    </message>
    <message>
        <source>the {camera} camera was moved by the alignment of {time}</source>
        <translation>{camera} 相机已在 {time} 的对准中被移动</translation>
    </message>
    <message>
        <source>the {camera} camera was moved by hand before the check of {time}</source>
        <translation>{camera} 相机在 {time} 的检验前被手动移动</translation>
    </message>
    <message>
        <source>the {camera} camera was moved on its stage, as the operator said on {time}</source>
        <translation>操作员在 {time} 表示 {camera} 相机已在其位移台上移动</translation>
    </message>
    <message>
        <source>the {camera} camera&apos;s place on the simulated rig&apos;s stage could not be restored on {time} ({reason})</source>
        <translation>{time} 时未能恢复 {camera} 相机在仿真装置位移台上的位置（{reason}）</translation>
    </message>
    <message>
        <source>the {camera} camera was moved by the alignment of {time}, stopped part way</source>
        <translation>{camera} 相机已在 {time} 的对准中被移动，对准中途停止</translation>
    </message>
    <message>
        <source>no free name beside it for the results</source>
        <translation>其旁边没有可用于结果的空闲文件名</translation>
    </message>
    <message>
        <source>holds no results to mark</source>
        <translation>其中没有可标记的结果</translation>
    </message>
    <message>
        <source>holds no camera {camera} (its cameras: {cameras})</source>
        <translation>不含相机 {camera}（其中的相机：{cameras}）</translation>
    </message>
    <message>
        <source>{name} is not a rotvis calibration file ({reason}): it was left as it is, and these results were written to {beside}</source>
        <translation>{name} 不是 rotvis 的标定文件（{reason}）：它保持原样，这些结果已写入 {beside}</translation>
    </message>
    <message>
        <source>rig description</source>
        <translation>装置描述</translation>
    </message>
    <message>
        <source>a worker process ended before its task was done: it was killed (out of memory, or by a signal) or could not start (a script that runs rotvis&apos;s workers keeps its own work under if __name__ == &quot;__main__&quot;:)</source>
        <translation>一个工作进程在任务完成前结束：它被终止（内存不足或收到信号），或无法启动（调用 rotvis 工作进程的脚本须把自己的工作放在 if __name__ == &quot;__main__&quot;: 之下）</translation>
    </message>
    <message>
        <source>cannot write the emulator&apos;s image file {path}</source>
        <translation>无法写入模拟器的图像文件 {path}</translation>
    </message>
    <message>
        <source>it runs free (each grab takes its next frame)</source>
        <translation>它自由运行（每次采集取其下一帧）</translation>
    </message>
    <message>
        <source>its pixel format {format} is not one rotvis reads (Mono8 to Mono16, RGB8, BGR8, RGBa8, BGRa8, Bayer 8 to 16 bits)</source>
        <translation>其像素格式 {format} 不是 rotvis 能读取的格式（Mono8 至 Mono16、RGB8、BGR8、RGBa8、BGRa8、8 至 16 位 Bayer）</translation>
    </message>
    <message>
        <source>no GenTL producer: name the producer&apos;s .cti (producer) or set GENICAM_GENTL64_PATH to its folder</source>
        <translation>没有 GenTL 生产者：请指定生产者的 .cti 文件（producer），或将 GENICAM_GENTL64_PATH 设为其所在文件夹</translation>
    </message>
    <message>
        <source>no frame within {timeout_s:g} s</source>
        <translation>{timeout_s:g} 秒内没有帧</translation>
    </message>
    <message>
        <source>the genicam backend needs the extra: pip install &apos;rotvis[genicam]&apos;</source>
        <translation>genicam 后端需要附加组件：pip install &apos;rotvis[genicam]&apos;</translation>
    </message>
    <message>
        <source>no GenTL producer at {path} (name the producer&apos;s .cti file)</source>
        <translation>{path} 处没有 GenTL 生产者（请指定生产者的 .cti 文件）</translation>
    </message>
    <message>
        <source>the GenTL producer {paths} cannot be loaded</source>
        <translation>无法加载 GenTL 生产者 {paths}</translation>
    </message>
    <message>
        <source>the pixel format stays {current}</source>
        <translation>像素格式保持为 {current}</translation>
    </message>
    <message>
        <source>the exposure stays as the camera has it</source>
        <translation>曝光保持相机当前的设置</translation>
    </message>
    <message>
        <source>the gain stays as the camera has it</source>
        <translation>增益保持相机当前的设置</translation>
    </message>
    <message>
        <source>it has no {feature} it lets be set</source>
        <translation>它没有可设置的 {feature}</translation>
    </message>
    <message>
        <source>no device has the serial number {serial} (the producer has: {serials})</source>
        <translation>没有序列号为 {serial} 的设备（该生产者有：{serials}）</translation>
    </message>
    <message>
        <source>no device {index}: the producer has {count} (serial numbers: {serials})</source>
        <translation>没有第 {index} 号设备：该生产者有 {count} 台（序列号：{serials}）</translation>
    </message>
    <message>
        <source>cannot open it (another program may have it)</source>
        <translation>无法打开（可能被其他程序占用）</translation>
    </message>
    <message>
        <source>{camera}: it has no {feature}: {consequence}</source>
        <translation>{camera}：它没有 {feature}：{consequence}</translation>
    </message>
    <message>
        <source>{camera}: its {feature} cannot be written: {consequence}</source>
        <translation>{camera}：其 {feature} 无法写入：{consequence}</translation>
    </message>
    <message>
        <source>it refused {feature} {value}</source>
        <translation>它拒绝了 {feature} {value}</translation>
    </message>
    <message>
        <source>{camera}: its {feature} has no {entry} (it has {entries}): {consequence}</source>
        <translation>{camera}：其 {feature} 没有 {entry}（它有 {entries}）：{consequence}</translation>
    </message>
    <message>
        <source>the software trigger failed</source>
        <translation>软件触发失败</translation>
    </message>
    <message>
        <source>the frame came incomplete</source>
        <translation>帧不完整</translation>
    </message>
    <message>
        <source>exposure</source>
        <translation>曝光</translation>
    </message>
    <message>
        <source>gain</source>
        <translation>增益</translation>
    </message>
    <message>
        <source>cannot open it (no such device, stream or file)</source>
        <translation>无法打开（没有该设备、视频流或文件）</translation>
    </message>
    <message>
        <source>the grab failed (no frame came)</source>
        <translation>采集失败（没有收到图像）</translation>
    </message>
    <message>
        <source>it does not let its {setting} be set</source>
        <translation>不允许设置{setting}</translation>
    </message>
    <message>
        <source>among the USB, network and emulated cameras</source>
        <translation>在 USB、网络和模拟相机中</translation>
    </message>
    <message>
        <source>among the USB and emulated cameras (network ones not looked for)</source>
        <translation>在 USB 和模拟相机中（未查找网络相机）</translation>
    </message>
    <message>
        <source>no such camera {where}; seen: {seen}</source>
        <translation>{where}没有这台相机；看到的：{seen}</translation>
    </message>
    <message>
        <source>pylon failed</source>
        <translation>pylon 出错</translation>
    </message>
    <message>
        <source>only pylon&apos;s camera emulator takes images from a file</source>
        <translation>只有 pylon 的相机模拟器能从文件取图像</translation>
    </message>
    <message>
        <source>the camera is gone (unplugged, or its connection lost)</source>
        <translation>相机已断开（被拔出，或连接丢失）</translation>
    </message>
    <message>
        <source>pylon could not set it up</source>
        <translation>pylon 无法设置该相机</translation>
    </message>
    <message>
        <source>the emulator did not take the image file</source>
        <translation>模拟器未接受该图像文件</translation>
    </message>
    <message>
        <source>not ready for a trigger within {seconds:g} s</source>
        <translation>{seconds:g} 秒内未准备好接受触发</translation>
    </message>
    <message>
        <source>no camera answers at that address</source>
        <translation>该地址没有相机应答</translation>
    </message>
    <message>
        <source>a replay has no exposure to set</source>
        <translation>回放没有可设置的曝光</translation>
    </message>
    <message>
        <source>a replay has no gain to set</source>
        <translation>回放没有可设置的增益</translation>
    </message>
    <message>
        <source>the image set has no frames of camera {camera}</source>
        <translation>图像集中没有相机 {camera} 的帧</translation>
    </message>
    <message>
        <source>cannot read {image}</source>
        <translation>无法读取 {image}</translation>
    </message>
    <message>
        <source>no more images (all {count} replayed)</source>
        <translation>没有更多图像（全部 {count} 张已回放）</translation>
    </message>
    <message>
        <source>no GRBL banner after a soft reset</source>
        <translation>软复位后没有 GRBL 启动信息</translation>
    </message>
    <message>
        <source>no status report</source>
        <translation>没有状态报告</translation>
    </message>
    <message>
        <source>an answer to {command} that GRBL does not give</source>
        <translation>对 {command} 的回答不是 GRBL 会给出的</translation>
    </message>
    <message>
        <source>a status report of {count} axes (GRBL has {least} to {most}: {axes})</source>
        <translation>状态报告中有 {count} 个轴（GRBL 有 {least} 到 {most} 个：{axes}）</translation>
    </message>
    <message>
        <source>its status report has the axes {axes}, its settings ($$) the travels of {travels}</source>
        <translation>其状态报告中的轴为 {axes}，而其设置（$$）中有行程的轴为 {travels}</translation>
    </message>
    <message>
        <source>a status report of {count} axes from a board of {board} ({axes})</source>
        <translation>{board} 轴的控制板（{axes}）给出了 {count} 个轴的状态报告</translation>
    </message>
    <message>
        <source>no axis {axis!r} (the board reports {axes})</source>
        <translation>没有轴 {axis!r}（控制板报告的轴为 {axes}）</translation>
    </message>
    <message>
        <source>{command}: alarm {code}</source>
        <translation>{command}：报警 {code}</translation>
    </message>
    <message>
        <source>alarm {code}</source>
        <translation>报警 {code}</translation>
    </message>
    <message>
        <source>a status report GRBL does not give</source>
        <translation>不是 GRBL 会给出的状态报告</translation>
    </message>
    <message>
        <source>an answer to {query} {axis} that is not axis=value</source>
        <translation>对 {query} {axis} 的回答不是 轴=值 的形式</translation>
    </message>
    <message>
        <source>reach {value:g}</source>
        <translation>到达 {value:g}</translation>
    </message>
    <message>
        <source>find its reference</source>
        <translation>找到参考点</translation>
    </message>
    <message>
        <source>the controller&apos;s answer to SAI? names no axes</source>
        <translation>控制器对 SAI? 的回答中没有任何轴</translation>
    </message>
    <message>
        <source>{command} failed: error {code}</source>
        <translation>{command} 失败：错误 {code}</translation>
    </message>
    <message>
        <source>no axis {axis!r} (the controller has {axes})</source>
        <translation>没有轴 {axis!r}（控制器有 {axes}）</translation>
    </message>
    <message>
        <source>{query} {axis} answered something that is not a number</source>
        <translation>{query} {axis} 的回答不是数值</translation>
    </message>
    <message>
        <source>ERR? answered something that is not an error number</source>
        <translation>ERR? 的回答不是错误编号</translation>
    </message>
    <message>
        <source>axis {axis} did not {goal} within {seconds:g} s; stopped at {position:g} {unit}</source>
        <translation>轴 {axis} 未能在 {seconds:g} 秒内{goal}；已停在 {position:g} {unit}</translation>
    </message>
    <message>
        <source>the pylon backend needs Basler&apos;s pypylon: pip install &apos;rotvis[basler]&apos;</source>
        <translation>pylon 后端需要 Basler 的 pypylon：pip install &apos;rotvis[basler]&apos;</translation>
    </message>
    <message>
        <source>axis {axis} did not reach {value:g} within {seconds:g} s</source>
        <translation>轴 {axis} 未能在 {seconds:g} 秒内到达 {value:g}</translation>
    </message>
    <message>
        <source>camera {camera}: backend {backend!r} is not one of opencv, replay, pylon, genicam</source>
        <translation>相机 {camera}：后端 {backend!r} 不是 opencv、replay、pylon、genicam 之一</translation>
    </message>
    <message>
        <source>the pi-gcs emulator has axes of its own; only grbl&apos;s takes a number of them</source>
        <translation>pi-gcs 仿真器有自己的轴；只有 grbl 的仿真器可以指定轴数</translation>
    </message>
    <message>
        <source>unknown driver {driver!r} (this version has: {drivers})</source>
        <translation>未知驱动 {driver!r}（本版本有：{drivers}）</translation>
    </message>
    <message>
        <source>no emulator for {driver!r} (this version emulates: {drivers})</source>
        <translation>没有 {driver!r} 的仿真器（本版本可仿真：{drivers}）</translation>
    </message>
    <message>
        <source>the hardware configuration has no camera {name!r} (it has {cameras})</source>
        <translation>硬件配置中没有相机 {name!r}（其中有：{cameras}）</translation>
    </message>
    <message>
        <source>simulated rig&apos;s state</source>
        <translation>仿真装置的状态</translation>
    </message>
    <message>
        <source>{role}: must map axes of the {name} to where they stand</source>
        <translation>{role}：必须给出 {name} 各轴到其所在位置的映射</translation>
    </message>
    <message>
        <source>the stage&apos;s {role} axis {axis!r} is none of its axes (it reports {axes})</source>
        <translation>位移台的 {role} 轴 {axis!r} 不是其轴之一（它报告的轴为 {axes}）</translation>
    </message>
    <message>
        <source>the {role} axis {axis!r} is none of its axes (it reports {axes})</source>
        <translation>{role} 轴 {axis!r} 不是其轴之一（它报告的轴为 {axes}）</translation>
    </message>
    <message>
        <source>no answer within {seconds:g} s</source>
        <translation>{seconds:g} 秒内没有应答</translation>
    </message>
    <message>
        <source>no answer within {seconds:g} s (an unfinished line: {line!r})</source>
        <translation>{seconds:g} 秒内没有应答（收到未完成的一行：{line!r}）</translation>
    </message>
    <message>
        <source>cannot open the port ({reason})</source>
        <translation>无法打开端口（{reason}）</translation>
    </message>
    <message>
        <source>the connection was lost ({reason})</source>
        <translation>连接已断开（{reason}）</translation>
    </message>
</context>
</TS>
